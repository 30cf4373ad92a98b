"""Where in the shaft's turn an outer-race defect rings the housing, in the simulator's own
output, with and without the impacts' pulses (docs/validation.md, "The load that turns, on
the records": the sink that follows the load and the impact interfere).

    .venv/bin/python benchmarks/sink_sectors.py [--seconds 1] [--set NAME=VALUE ...]

Runs config/cwru_6205_outer_race.yaml (and ``--set``) twice per setting of
``forcing.load_following`` (true, false): as it is, and with the outer race's impact pulses
dropped (its events kept, for their times: what is left is the quasi-static sink's unload
and reload). Per impact the peak of |housing acceleration| over half a BPFO period from its
time; printed: the median peak in each 30 degrees of the shaft's turn (the shaft angle from
t = 0) and the largest over the smallest. The first 0.1 s is left out (the start-up).
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np

from bearing_sim_ros.config.scenario import load_scenario
from bearing_sim_ros.physics.faults import outer_race
from bearing_sim_ros.physics.kernels.types import Pulses
from bearing_sim_ros.physics.simulator import Simulator

ROOT = Path(__file__).resolve().parents[1]
SETTLE = 0.1


def sectors(assignments: list[str], seconds: float, pulses: bool) -> np.ndarray:
    """The median impact peak (m/s^2) per 30 degrees of the shaft's turn."""
    events = outer_race.OuterRaceDefect.events
    if not pulses:
        def without(self, *args):
            e, _, w = events(self, *args)
            return e, Pulses.empty(), w
        outer_race.OuterRaceDefect.events = without
    try:
        sc = load_scenario([str(ROOT / "config" / "cwru_6205_outer_race.yaml")], assignments)
        sim = Simulator(sc.model, record="accel")
        chunk = sim.advance(SETTLE + seconds)
    finally:
        outer_race.OuterRaceDefect.events = events
    rate = 1.0 / sc.model.dt
    a = np.abs(chunk.housing_accel)
    t = np.asarray(chunk.impacts.t)
    shaft_hz = sc.model.speed_rpm / 60.0
    span = int(rate / (2.0 * 107.0))
    t = t[(t > SETTLE) & (t * rate + span < a.size)]
    peaks = np.array([a[int(x * rate):int(x * rate) + span].max() for x in t])
    sector = ((2.0 * math.pi * shaft_hz * t) % (2.0 * math.pi) / (math.pi / 6.0)).astype(int)
    return np.array([np.median(peaks[sector == k]) if np.any(sector == k) else np.nan
                     for k in range(12)])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seconds", type=float, default=1.0)
    ap.add_argument("--set", action="append", default=[], metavar="NAME=VALUE")
    a = ap.parse_args()
    print(f"{'':34s} median peak per 30 degrees of the shaft's turn (m/s^2)"
          f"{'':26s}max/min")
    for follow in ("true", "false"):
        for pulses in (True, False):
            v = sectors([*a.set, f"forcing.load_following={follow}"], a.seconds, pulses)
            label = f"load_following {follow:5s} {'impacts' if pulses else 'sink only'}"
            print(f"{label:34s} " + " ".join(f"{x:6.1f}" for x in v)
                  + f"   {np.nanmax(v) / np.nanmin(v):5.1f}")


if __name__ == "__main__":
    main()
