"""Recordings that are not bags: a real rig's accelerometer in, the monitor's analysis out.

    rec = read_recording("1797_OR@6_7_DE12.npz", rate=12000.0)          # CWRU, in g
    report, analyzer = analyze_recording(rec, params)                    # bearing and speed

Formats (by suffix):
- ``.mat`` (CWRU Bearing Data Center, scipy.io): the ``*_DE_time`` array (``channel``
  ``DE``, ``FE`` or ``BA``), ``*RPM`` if present; in g; the rate must be given (12 or 48 kHz);
- ``.npz``: an array named ``channel`` (``DE`` by default, as the public CWRU conversion
  writes them), or the only array; in g by default (that conversion's unit);
- ``.wav``: the rate from the file, ``channel`` an index (0 by default); in m/s^2 unless
  ``units`` says g;
- ``.csv``: a header row; ``channel`` a column name or index (the first column that is not
  ``t``/``time`` by default); the rate given, or from a ``t``/``time`` column (s); in m/s^2
  unless ``units`` says g.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import BearingSimError, StreamError

G = 9.80665
UNITS = ("m/s^2", "g")
SUFFIXES = (".mat", ".npz", ".wav", ".csv")


@dataclass
class ExternalRecording:
    source: Path
    accel: np.ndarray     # m/s^2
    rate: float           # Hz
    channel: str
    rpm: float | None     # from the file, when it says


def is_recording(path: str | Path) -> bool:
    p = Path(path)
    return p.is_file() and p.suffix.lower() in SUFFIXES


def read_recording(path: str | Path, rate: float | None = None, channel: str | None = None,
                   units: str | None = None) -> ExternalRecording:
    """Read an accelerometer channel (m/s^2) of a recording that is not a bag."""
    p = Path(path)
    suffix = p.suffix.lower()
    if suffix not in SUFFIXES:
        raise StreamError(f"{p}: not a recording this command reads (a bag directory, or a "
                          f"file ending in {', '.join(SUFFIXES)})")
    if units is not None and units not in UNITS:
        raise BearingSimError(f"--units {units!r} is invalid: valid is one of "
                              + ", ".join(UNITS))
    if rate is not None and not (math.isfinite(rate) and rate > 0):
        raise BearingSimError(f"--rate {rate:g} is invalid: valid is a sample rate > 0 Hz")
    try:
        x, file_rate, name, rpm, default_units = _READERS[suffix](p, channel)
    except OSError as e:
        raise StreamError(f"{p}: cannot be read: {e.strerror or e}") from None
    rate = rate or file_rate
    if rate is None:
        raise BearingSimError(f"{p} does not say its sample rate: give it with --rate HZ")
    x = np.asarray(x, dtype=np.float64).reshape(-1)
    if x.size < 64 or not np.all(np.isfinite(x)):
        raise StreamError(f"{p}: channel {name} has {x.size} samples"
                          + ("" if x.size < 64 else ", some not finite")
                          + ": nothing to analyse")
    scale = G if (units or default_units) == "g" else 1.0
    return ExternalRecording(p, x * scale, float(rate), name, rpm)


def _pick(keys: list[str], channel: str | None, what: str, p: Path) -> str:
    if channel is not None:
        if channel in keys:
            return channel
        raise StreamError(f"{p}: no {what} {channel!r} (it has {', '.join(keys)})")
    return keys[0]


def _mat(p: Path, channel: str | None):
    from scipy import io

    try:
        d = io.loadmat(p)
    except (ValueError, NotImplementedError) as e:
        raise StreamError(f"{p}: not a MATLAB file scipy reads: {e}") from None
    want = (channel or "DE").upper()
    keys = sorted(k for k in d if k.endswith(f"_{want}_time"))
    if not keys:
        chans = sorted({k.rsplit("_", 2)[-2] for k in d if k.endswith("_time")})
        raise StreamError(f"{p}: no {want} channel (the CWRU *_{want}_time array); it has "
                          f"{', '.join(chans) or 'none'}")
    rpm_keys = [k for k in d if k.endswith("RPM")]
    rpm = float(np.ravel(d[rpm_keys[0]])[0]) if rpm_keys else None
    return d[keys[0]], None, want, rpm, "g"


def _npz(p: Path, channel: str | None):
    try:
        d = np.load(p)
    except ValueError as e:
        raise StreamError(f"{p}: not a numpy .npz file: {e}") from None
    keys = list(d.keys())
    name = _pick(keys, channel or ("DE" if "DE" in keys else None), "array", p)
    return d[name], None, name, None, "g"


def _wav(p: Path, channel: str | None):
    import soundfile as sf

    try:
        data, rate = sf.read(p, always_2d=True, dtype="float64")
    except RuntimeError as e:
        raise StreamError(f"{p}: not a WAV file soundfile reads: {e}") from None
    idx = _index(channel, data.shape[1], p)
    return data[:, idx], float(rate), str(idx), None, "m/s^2"


def _index(channel: str | None, n: int, p: Path) -> int:
    try:
        idx = int(channel) if channel is not None else 0
    except ValueError:
        raise StreamError(f"{p}: channel {channel!r} is not an index 0..{n - 1}") from None
    if not 0 <= idx < n:
        raise StreamError(f"{p}: channel {idx} is not an index 0..{n - 1}")
    return idx


def _csv(p: Path, channel: str | None):
    with open(p, newline="") as fh:
        rows = list(csv.reader(fh))
    if len(rows) < 2:
        raise StreamError(f"{p}: a CSV needs a header row and samples")
    head = [h.strip() for h in rows[0]]
    try:
        data = np.array([[float(v) for v in r] for r in rows[1:] if r], dtype=np.float64)
    except ValueError as e:
        raise StreamError(f"{p}: not numbers below the header: {e}") from None
    time_cols = [i for i, h in enumerate(head) if h.lower() in ("t", "time", "t_s")]
    if channel is not None and channel in head:
        idx = head.index(channel)
    elif channel is not None:
        idx = _index(channel, len(head), p)
    else:
        idx = next((i for i in range(len(head)) if i not in time_cols), None)
        if idx is None:
            raise StreamError(f"{p}: no column besides time")
    rate = None
    if time_cols and data.shape[0] > 2:
        t = data[:, time_cols[0]]
        span = float(t[-1] - t[0])  # over the whole column: rounding of each t averages out
        rate = (t.size - 1) / span if span > 0 else None
    return data[:, idx], rate, head[idx], None, "m/s^2"


_READERS = {".mat": _mat, ".npz": _npz, ".wav": _wav, ".csv": _csv}


def analyze_recording(rec: ExternalRecording, params, window: float | None = None,
                      band: tuple[float, float] | None = None, settings=None):
    """(report, analyzer): the monitor's analysis of the last ``window`` seconds (all of it
    by default) with the bearing and speed of ``params`` (ModelParameters) and the monitor's
    ``settings`` (config/settings.MonitorSettings: levels, fault-type rules; None: the
    defaults)."""
    from ..monitor.analysis import BlockAnalyzer
    from ..monitor.configure import decision_options
    from ..monitor.diagnosis import FaultFrequencies
    from ..physics.kinematics import kinematics

    b = params.bearing
    kin = kinematics(params.speed_rpm, b.pitch_diameter, b.ball_diameter, b.n_balls)
    span = rec.accel.size / rec.rate
    analyzer = BlockAnalyzer(rec.rate, kin.bpfo, window=min(window or span, span), band=band,
                             frequencies=FaultFrequencies.of(kin), **decision_options(settings))
    analyzer.attributable = False
    analyzer.add_block(0, rec.accel)
    return analyzer.report(), analyzer


__all__ = ["ExternalRecording", "SUFFIXES", "UNITS", "analyze_recording", "is_recording",
           "read_recording"]
