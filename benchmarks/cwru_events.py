"""The impacts of the CWRU records one by one, real beside simulated (issue 26: why the real
impulsiveness grows with the defect's size and the simulated one does not).

    .venv/bin/python benchmarks/cwru_events.py [--sim] [--seconds 5] [--set NAME=VALUE ...]
                                               [--fold | --cage | --decay | --lock]

For each of the fourteen records (offline.cwru.RECORDS; with ``--sim`` also its scenario,
``--seconds`` long): the housing signal band-passed over 2-4.5 kHz (the rig's resonance band,
where every faulty record rings), its envelope (monitor/analysis.envelope: an FFT mask and
the analytic signal),
and one event per fault period (the envelope's largest local maximum, peaks at least 0.7 of
a period apart). Printed per record: the events' count, their coefficient of variation, the
10/50/90 % points of their peaks (m/s^2), the share of events above three times the median
("strong"), the modulation of the event sequence at 1X, 2X and FTF (the largest |mean of
(peak - mean) e^(-2 pi i f t)| / mean within +-2 % of the line: 1 = the peaks go from 0 to
twice their mean once per period), and the signal's kurtosis. With ``--fold``: the peaks
folded on the shaft's turn instead (the shaft's rate within +-2 % of 1X where the sequence's
modulation is largest; twelve sectors of 30 degrees, the first at the turn's phase 0 of the
fold, arbitrary), each sector's median peak over the record's median: where in the turn the
strong impacts come, and how sharply.

With ``--cage``: the ball set's own lines in the envelope instead. When the balls differ (in
size, in load), the impacts on a defect repeat once per round of the ball set past it,
every Z impacts, at the rate ``f_set``: FTF for an outer-race defect (the balls pass a
fixed point) and a ball defect, ``f_r - FTF`` for an inner-race defect (the defect turns
through the ball set). A random pattern of Z balls puts comparable lines at every k f_set,
k = 1 .. Z - 1 (its discrete Fourier transform); a pattern that goes once around the set
(one lobe) puts them at k = 1 and Z - 1 only. Printed: the medians over 1 s windows of the
envelope lines over the floor (monitor/signature.envelope_lines, as the calibration's
figures) at k f_set for k = 1, 2,
3 and Z - 3 .. Z - 1 (k = 4 and 5 of the 9-ball 6205 fall on shaft lines: BPFO - 2X and 2X,
BPFI - 3X and 3X), and at 1X.

With ``--decay``: how an impact's ring dies away. The envelope (as above) from each event
over one fault period, the median over the events, sample by sample: the time after the
peak at which it first falls to 1/e of its height over the period's last 40 % (the floor
between impacts), the time from there to 1/e^2 (the ring's e-folding time in its tail), the
peak over that floor, and the band's rms in the second half of each period (but its last
eighth, where the next strike's band-limited onset is) over its rms in the first quarter
after each impact (how much of the ringing goes on between the strikes). A single mode of
damping ratio zeta at f_n rings down in 1 / (zeta 2 pi f_n) (1.6 ms for zeta = 0.03 at
3.3 kHz); the band's own resolution is about 0.4 ms, a ring longer than about a quarter of
the period reads short (the floor is then part of it), and the rms between the strikes of a
ring that has died reads about 0.05 (the band's sharp edges): tests/offline/test_cwru_path.py.

With ``--lock``: what the strong impacts keep time with. The envelope's maxima at least 1 ms
apart that stand above LOCK times its median, and their phase coherence (the length of the
mean of e^(-2 pi i f t) over their times, searched within +-2 % of the line: 1 when every
one comes at the same phase of the line, about 2/sqrt(n) for n times at random, the largest
over the search's some 40 independent frequencies in 10 s) at the fault
frequency, 1X and FTF: a strike of the defect keeps time with the fault frequency, one
chosen by the shaft's turn with 1X as well, one chosen by the ball set's round with FTF.

What it showed on 2026-12-20 (docs/validation.md, fault size and location): the 0.021 in
outer-race records at 6:00 and 12:00 and the 0.014 in inner race have about one strong
impact per revolution (23-26 % and 16 % of the events above three medians, the 1X
modulation 0.4-0.7); the 0.007 in records are regular (cv 0.2-0.3 in the load zone).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
from scipy import signal

from bearing_sim_ros.config.files import parse_assignment
from bearing_sim_ros.monitor.analysis import envelope, kurtosis
from bearing_sim_ros.monitor.diagnosis import FaultFrequencies
from bearing_sim_ros.monitor.signature import envelope_lines
from bearing_sim_ros.offline.cwru import (
    RECORDS,
    fault_frequency,
    frequencies,
    scenario_parameters,
    simulate,
)
from bearing_sim_ros.offline.recordings import read_recording

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT.parent / "shared" / "data" / "cwru"
CONFIG = ROOT / "config"
BAND = (2000.0, 4500.0)
#: --lock: the impacts counted, envelope maxima above this many times its median
LOCK = 6.0


def event_index(x: np.ndarray, rate: float, fault_hz: float
                ) -> tuple[np.ndarray, np.ndarray]:
    """(the envelope of the band (the monitor's), the samples of its largest maximum per
    fault period)."""
    env = envelope(x, rate, BAND)
    idx, _ = signal.find_peaks(env, distance=max(int(0.7 * rate / fault_hz), 1))
    return env, idx


def events(x: np.ndarray, rate: float, fault_hz: float) -> tuple[np.ndarray, np.ndarray]:
    """(times s, peaks m/s^2) of one envelope maximum per fault period."""
    env, idx = event_index(x, rate, fault_hz)
    return idx / rate, env[idx]


def scan(t: np.ndarray, weights: np.ndarray, line_hz: float, points: int
         ) -> tuple[np.ndarray, np.ndarray]:
    """(frequencies, |sum of weight e^(-2 pi i f t)| over the times ``t``) at ``points``
    frequencies within +-2 % of ``line_hz``."""
    f = np.linspace(0.98 * line_hz, 1.02 * line_hz, points)
    return f, np.abs(np.exp(-2j * np.pi * np.outer(f, t)) @ weights)


def modulation(t: np.ndarray, peaks: np.ndarray, line_hz: float) -> float:
    """The event sequence's modulation depth at ``line_hz`` (searched within +-2 %)."""
    a = scan(t, peaks - peaks.mean(), line_hz, 401)[1] / len(peaks)
    return float(a.max() / peaks.mean())


def fold(t: np.ndarray, peaks: np.ndarray, shaft_hz: float, sectors: int = 12
         ) -> np.ndarray:
    """Each of ``sectors`` equal sectors of the shaft's turn: the median peak of the events
    in it over the median of all (the turn's rate: the largest modulation within +-2 %)."""
    f, a = scan(t, peaks - peaks.mean(), shaft_hz, 2001)
    sector = np.minimum(((t * f[int(a.argmax())]) % 1.0 * sectors).astype(int), sectors - 1)
    med = float(np.median(peaks))
    return np.array([np.median(peaks[sector == i]) / med if np.any(sector == i) else 0.0
                     for i in range(sectors)])


def fold_row(label: str, x: np.ndarray, rate: float, fault_hz: float, shaft_hz: float,
             ftf_hz: float) -> str:
    t, pk = events(x, rate, fault_hz)
    v = fold(t, pk, shaft_hz)
    return f"{label:24s} " + " ".join(f"{c:5.2f}" for c in v) + f"   {v.max() / v.min():6.1f}"


def decay(x: np.ndarray, rate: float, fault_hz: float
          ) -> tuple[float, float, float, float]:
    """(ms to the first 1/e, ms from there to 1/e^2, peak over floor) of the median envelope
    of one fault period after each event, and the band's rms over the second half of the
    periods over its rms over their first quarter (the module's ``--decay``)."""
    env, idx = event_index(x, rate, fault_hz)
    n = int(rate / fault_hz)
    idx = idx[idx + n < env.size]
    periods = env[idx[:, None] + np.arange(n)]
    ring = np.median(periods, axis=0)
    # the second half but its last eighth, where the next strike's band-limited onset is
    between = float(np.sqrt(np.mean(periods[:, n // 2:n - n // 8] ** 2)
                            / np.mean(periods[:, :n // 4] ** 2)))
    floor = float(np.median(ring[int(0.6 * n):]))
    over = ring - floor
    first = int(np.argmax(over < over[0] / np.e))
    second = int(np.argmax(over < over[0] / np.e ** 2))
    return (1e3 * first / rate, 1e3 * max(second - first, 0) / rate, float(ring[0] / floor),
            between)


def decay_row(label: str, x: np.ndarray, rate: float, fault_hz: float, shaft_hz: float,
              ftf_hz: float) -> str:
    first, tail, contrast, between = decay(x, rate, fault_hz)
    return f"{label:24s} {first:8.2f} {tail:8.2f} {contrast:10.1f} {between:8.2f}"


def coherence(t: np.ndarray, line_hz: float) -> tuple[float, float]:
    """(frequency, phase coherence) of the times ``t`` (s): the largest |mean of
    e^(-2 pi i f t)| for f within +-2 % of ``line_hz``."""
    f, a = scan(t, np.full(t.size, 1.0 / t.size), line_hz, 4001)
    i = int(a.argmax())
    return float(f[i]), float(a[i])


def lock_row(label: str, x: np.ndarray, rate: float, fault_hz: float, shaft_hz: float,
             ftf_hz: float) -> str:
    env = envelope(x, rate, BAND)
    idx, _ = signal.find_peaks(env, distance=max(int(1e-3 * rate), 1))
    t = idx[env[idx] > LOCK * np.median(env)] / rate
    if t.size < 10:
        return f"{label:24s} {t.size / (x.size / rate):7.1f}      (fewer than 10)"
    cells = " ".join(f"{coherence(t, hz)[1]:6.2f}" for hz in (fault_hz, shaft_hz, ftf_hz))
    return f"{label:24s} {t.size / (x.size / rate):7.1f} {cells}"


def set_rate(fault: str, fr: FaultFrequencies) -> float:
    """The rate (Hz) at which the ball set goes once past the defect of a case's fault."""
    return fr.shaft - fr.ftf if fault == "bpfi" else fr.ftf


def line_table(x: np.ndarray, rate: float, fr: FaultFrequencies, lines_hz: list[float],
               window_s: float = 1.0) -> np.ndarray:
    """The median over windows of ``window_s`` of each line's envelope peak over the floor."""
    n = int(round(window_s * rate))
    rows = [envelope_lines(x[i:i + n] - x[i:i + n].mean(), rate, fr, lines_hz)[0]
            for i in range(0, x.size - n + 1, n)]
    return np.median(np.array(rows), axis=0)


def cage_row(label: str, x: np.ndarray, rate: float, fault: str, fr: FaultFrequencies,
             n_balls: int) -> str:
    base = set_rate(fault, fr)
    ks = [1, 2, 3, n_balls - 3, n_balls - 2, n_balls - 1]
    v = line_table(np.asarray(x, dtype=np.float64), rate, fr,
                   [k * base for k in ks] + [fr.shaft])
    return (f"{label:24s} {base:6.2f}  " + " ".join(f"{c:5.1f}" for c in v[:3]) + " | "
            + " ".join(f"{c:5.1f}" for c in v[3:6]) + f"   {v[6]:5.1f}")


def row(label: str, x: np.ndarray, rate: float, fault_hz: float, shaft_hz: float,
        ftf_hz: float) -> str:
    t, pk = events(x, rate, fault_hz)
    q = np.percentile(pk, [10, 50, 90])
    strong = float(np.mean(pk > 3.0 * q[1]))
    mods = [modulation(t, pk, f) for f in (shaft_hz, 2.0 * shaft_hz, ftf_hz)]
    kurt = kurtosis(x)
    return (f"{label:24s} {len(pk):5d} {pk.std() / pk.mean():5.2f} "
            f"{q[0]:6.2f} {q[1]:6.2f} {q[2]:6.2f} {strong:6.2f} "
            f"{mods[0]:5.2f} {mods[1]:5.2f} {mods[2]:5.2f} {kurt:6.1f}")


def record_arguments(doc: str, seconds: float) -> argparse.ArgumentParser:
    """The parser of a script over the fourteen records: its docstring's first line, and
    ``--sim``, ``--seconds`` (default ``seconds``), ``--set`` (benchmarks/cwru_floor.py too)."""
    ap = argparse.ArgumentParser(description=doc.split("\n")[0])
    ap.add_argument("--sim", action="store_true", help="also each record's scenario")
    ap.add_argument("--seconds", type=float, default=seconds,
                    help="simulated seconds per case")
    ap.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                    help="change a shared parameter of the scenarios")
    return ap


def record_signals(a, records=RECORDS[1:]):
    """For each of ``records``: (its case, flat parameters with ``a.set``, kinematics,
    fault frequencies, the rate its fault strikes at, [("real", the record), and with
    ``a.sim`` ("sim", ``a.seconds`` of its scenario)]): the loop of the scripts over the
    records made by :func:`record_arguments` (benchmarks/cwru_floor.py, cwru_modes.py)."""
    overrides = dict(parse_assignment(s) for s in a.set)
    for case in records:
        flat = {**scenario_parameters(case, CONFIG, overrides), "daq_rate": case.rate}
        kin, fr = frequencies(flat)
        rows = [("real", read_recording(DATA / case.record, rate=case.rate).accel)]
        if a.sim:
            rows.append(("sim", simulate(flat, a.seconds)))
        yield case, flat, kin, fr, fault_frequency(case, kin), rows


def main() -> None:
    ap = record_arguments(__doc__, 5.0)
    mode = ap.add_mutually_exclusive_group()
    mode.add_argument("--fold", action="store_true",
                      help="the peaks folded on the shaft's turn, twelve sectors")
    mode.add_argument("--cage", action="store_true",
                      help="the envelope lines at the ball set's harmonics")
    mode.add_argument("--decay", action="store_true",
                      help="how an impact's ring dies away (the median envelope after it)")
    mode.add_argument("--lock", action="store_true",
                      help="what the strong impacts keep time with (fault, 1X, FTF)")
    a = ap.parse_args()
    if a.cage:
        print(f"{'record':24s} {'f_set':>6s}  lines over the floor at k f_set, "
              "k = 1 2 3 | Z-3 Z-2 Z-1   and 1X")
    elif a.decay:
        print(f"{'record':24s} {'1/e ms':>8s} {'tail ms':>8s} {'peak/floor':>10s} "
              f"{'between':>8s}")
    elif a.lock:
        print(f"{'record':24s} {'per s':>7s} coherence at {'fault':>6s} {'1X':>6s} "
              f"{'FTF':>6s}   (impacts above {LOCK:g} medians of the envelope)")
    elif a.fold:
        print(f"{'record':24s} median peak per 30 degrees of the shaft's turn / the "
              "record's median" + " " * 23 + "max/min")
    else:
        print(f"{'record':24s} {'n':>5s} {'cv':>5s} {'p10':>6s} {'p50':>6s} {'p90':>6s} "
              f"{'strong':>6s} {'1X':>5s} {'2X':>5s} {'FTF':>5s} {'kurt':>6s}")
    show = (fold_row if a.fold else decay_row if a.decay else lock_row if a.lock
            else row)
    for case, flat, kin, fr, fault_hz, signals in record_signals(a):
        lines = (fault_hz, kin.shaft_hz, kin.ftf)
        for label, x in signals:
            if a.cage:
                text = cage_row(f"{case.name} {label}", x, case.rate, case.fault, fr,
                                int(flat["bearing.n_balls"]))
            else:
                text = show(f"{case.name} {label}", x, case.rate, *lines)
            print(text, flush=True)


if __name__ == "__main__":
    main()
