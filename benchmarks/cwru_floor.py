"""The CWRU records' broadband floor and lines, real beside simulated (issue 26, items 1 and
6: what in a record is the running machine's broadband vibration, what is a line of its
own).

    .venv/bin/python benchmarks/cwru_floor.py [--sim] [--seconds 3] [--set NAME=VALUE ...]
                                              [--tones]

For each of the fourteen records (offline.cwru.RECORDS; with ``--sim`` also its scenario):
the floor in bands up to 6 kHz (the 12 kHz records) or 20 kHz (the 48 kHz baseline), as the
median of a Welch spectrum of 2 Hz bins over the band, in (m/s^2)/sqrt(Hz). The median of
a band is its broadband level whatever lines stand in it (a line fills a few bins of
hundreds), so it is the measure of the machine's floor that the records' tones and the
faults' harmonics do not move, where the band's power (docs/validation.md, the baseline's
power in bands) is the lines'.

With ``--tones``: the baseline's strongest lines instead (2 s Welch segments, 0.5 Hz bins;
each line the power within +-1.5 Hz), their share of the record's power, and every record's
rms in the same +-1.5 Hz around the baseline's four strongest lines in 3.9-4.5 kHz: whether
the other records carry them.
"""

from __future__ import annotations

import os
import sys

import numpy as np
from scipy import signal

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cwru_events import DATA, record_arguments, record_signals  # noqa: E402

from bearing_sim_ros.offline.cwru import RECORDS  # noqa: E402
from bearing_sim_ros.offline.recordings import read_recording  # noqa: E402

#: the bands of the floor (Hz); a record at 12 kHz shows those below 6 kHz
BANDS = ((100.0, 1000.0), (1000.0, 2000.0), (2000.0, 3000.0), (3000.0, 3900.0),
         (3900.0, 4500.0), (4500.0, 6000.0), (6000.0, 8000.0), (8000.0, 10000.0),
         (10000.0, 12000.0), (12000.0, 14000.0), (14000.0, 16000.0), (16000.0, 18000.0),
         (18000.0, 20000.0))
#: half-width of a line (Hz) in --tones
LINE = 1.5


def spectrum(x: np.ndarray, rate: float, bin_hz: float) -> tuple[np.ndarray, np.ndarray]:
    """Welch's one-sided density ((m/s^2)^2/Hz) in bins of ``bin_hz``."""
    return signal.welch(x, rate, nperseg=int(round(rate / bin_hz)))


def floor(x: np.ndarray, rate: float) -> list[float]:
    """The median density ((m/s^2)/sqrt(Hz)) of each band of BANDS below 0.5 rate, 2 Hz
    bins."""
    f, p = spectrum(x, rate, 2.0)
    return [float(np.sqrt(np.median(p[(f >= lo) & (f < hi)])))
            for lo, hi in BANDS if hi <= 0.5 * rate]


def lines(f: np.ndarray, p: np.ndarray, lo: float, hi: float, count: int
          ) -> list[tuple[float, float]]:
    """The ``count`` strongest lines in lo..hi of the spectrum (f, p) (:func:`spectrum`, 0.5
    Hz bins), strongest first: (frequency Hz, share of the power), each the power within
    +-LINE of a local maximum."""
    total = float(p.sum())
    band = np.flatnonzero((f >= lo) & (f < hi))
    peaks, _ = signal.find_peaks(p[band], distance=int(4 * LINE / (f[1] - f[0])))
    out = []
    for k in band[peaks][np.argsort(p[band][peaks])[::-1][:count]]:
        near = np.abs(f - f[k]) <= LINE
        out.append((float(f[k]), float(p[near].sum() / total)))
    return out


def line_rms(f: np.ndarray, p: np.ndarray, at: list[float]) -> float:
    """The rms (m/s^2) of the spectrum (f, p) within +-LINE of each frequency of ``at``."""
    near = np.zeros(f.shape, dtype=bool)
    for c in at:
        near |= np.abs(f - c) <= LINE
    return float(np.sqrt(p[near].sum() * (f[1] - f[0])))


def show_tones() -> None:
    base = RECORDS[0]
    x = read_recording(DATA / base.record, rate=base.rate).accel
    print(f"the baseline ({base.record}, {base.rate / 1e3:g} kHz, rms {x.std():.3f} m/s^2): "
          "its strongest lines, frequency (Hz) and share of its power")
    f, p = spectrum(x, base.rate, 0.5)
    found = {}
    for lo, hi, n in ((100.0, 1500.0, 8), (3900.0, 4500.0, 6), (8000.0, 9000.0, 2)):
        found[lo] = lines(f, p, lo, hi, n)
        print(f"  {lo / 1e3:g}-{hi / 1e3:g} kHz: "
              + "  ".join(f"{hz:.1f} {100 * s:.1f} %" for hz, s in sorted(found[lo]))
              + f"   (together {100 * sum(s for _, s in found[lo]):.1f} %)")
    four = sorted(hz for hz, _ in found[3900.0][:4])
    gaps = np.diff(four)
    print(f"  the four in 3.9-4.5 kHz: {', '.join(f'{hz:.1f}' for hz in four)} Hz, "
          f"spaced {', '.join(f'{g:.1f}' for g in gaps)} Hz")
    print("every record's rms within +-1.5 Hz of those four (m/s^2), and its rms:")
    for case in RECORDS:
        y = read_recording(DATA / case.record, rate=case.rate).accel
        rms = line_rms(*spectrum(y, case.rate, 0.5), four)
        print(f"  {case.name:22s} {rms:7.3f}   rms {y.std():6.3f}")


def main() -> None:
    ap = record_arguments(__doc__, 3.0)
    ap.add_argument("--tones", action="store_true", help="the baseline's lines instead")
    a = ap.parse_args()
    if a.tones:
        show_tones()
        return
    print("median density per band, (m/s^2)/sqrt(Hz); kHz: "
          + " ".join(f"{lo / 1e3:g}-{hi / 1e3:g}" for lo, hi in BANDS))
    for case, _, _, _, _, rows in record_signals(a, RECORDS):
        for label, x in rows:
            print(f"{case.name:19s} {label:4s} "
                  + " ".join(f"{v:8.2e}" for v in floor(x, case.rate)), flush=True)


if __name__ == "__main__":
    main()
