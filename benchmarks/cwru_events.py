"""The impacts of the CWRU records one by one, real beside simulated (issue 26: why the real
impulsiveness grows with the defect's size and the simulated one does not).

    .venv/bin/python benchmarks/cwru_events.py [--sim] [--seconds 5] [--set NAME=VALUE ...]

For each of the fourteen records (offline.cwru.RECORDS; with ``--sim`` also its scenario,
``--seconds`` long): the housing signal band-passed over 2-4.5 kHz (the rig's resonance band,
where every faulty record rings), its envelope (monitor/analysis.envelope: an FFT mask and
the analytic signal),
and one event per fault period (the envelope's largest local maximum, peaks at least 0.7 of
a period apart). Printed per record: the events' count, their coefficient of variation, the
10/50/90 % points of their peaks (m/s^2), the share of events above three times the median
("strong"), the modulation of the event sequence at 1X, 2X and FTF (the largest |mean of
(peak - mean) e^(-2 pi i f t)| / mean within +-2 % of the line: 1 = the peaks go from 0 to
twice their mean once per period), and the signal's kurtosis.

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
from bearing_sim_ros.offline.cwru import RECORDS, frequencies, scenario_parameters, simulate
from bearing_sim_ros.offline.recordings import read_recording

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT.parent / "shared" / "data" / "cwru"
CONFIG = ROOT / "config"
BAND = (2000.0, 4500.0)


def events(x: np.ndarray, rate: float, fault_hz: float) -> tuple[np.ndarray, np.ndarray]:
    """(times s, peaks m/s^2) of one envelope maximum per fault period (the monitor's
    envelope of the band)."""
    env = envelope(x, rate, BAND)
    idx, _ = signal.find_peaks(env, distance=max(int(0.7 * rate / fault_hz), 1))
    return idx / rate, env[idx]


def modulation(t: np.ndarray, peaks: np.ndarray, line_hz: float) -> float:
    """The event sequence's modulation depth at ``line_hz`` (searched within +-2 %)."""
    f = np.linspace(0.98 * line_hz, 1.02 * line_hz, 401)
    a = np.abs(np.exp(-2j * np.pi * np.outer(f, t)) @ (peaks - peaks.mean())) / len(peaks)
    return float(a.max() / peaks.mean())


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


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sim", action="store_true", help="also each record's scenario")
    ap.add_argument("--seconds", type=float, default=5.0, help="simulated seconds per case")
    ap.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                    help="change a shared parameter of the scenarios")
    a = ap.parse_args()
    overrides = dict(parse_assignment(s) for s in a.set)
    print(f"{'record':24s} {'n':>5s} {'cv':>5s} {'p10':>6s} {'p50':>6s} {'p90':>6s} "
          f"{'strong':>6s} {'1X':>5s} {'2X':>5s} {'FTF':>5s} {'kurt':>6s}")
    for case in RECORDS[1:]:
        flat = {**scenario_parameters(case, CONFIG, overrides), "daq_rate": case.rate}
        kin, _ = frequencies(flat)
        fault_hz = {"bpfo": kin.bpfo, "bpfi": kin.bpfi, "2bsf": 2.0 * kin.bsf}[case.fault]
        lines = (fault_hz, kin.shaft_hz, kin.ftf)
        real = read_recording(DATA / case.record, rate=case.rate).accel
        print(row(case.name + " real", real, case.rate, *lines), flush=True)
        if a.sim:
            print(row(case.name + " sim", simulate(flat, a.seconds), case.rate, *lines),
                  flush=True)


if __name__ == "__main__":
    main()
