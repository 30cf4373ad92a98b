"""The phase table's grid: one point per time step against two, each against Eq. 22 solved
at every RK4 stage (Simulator(method="direct"), no table), and the time to fill the tables.

    .venv/bin/python benchmarks/table_grid.py [--seconds 0.1]

For the default outer-race case, an inner-race case and the healthy bearing (Table 1/2,
1500 rpm, 100 N, dt = 0.5 us): the relative RMS difference of the housing and shaft
accelerations of the fast path from the direct path, with GRID_PER_STEP = 1 (today) and 2
(before issue 15), and between the two; then the table fill time of each (the best of 3).
"""

from __future__ import annotations

import argparse
import os
import platform
import time

import numpy as np

from bearing_sim_ros.physics import simulator as sim_mod
from bearing_sim_ros.physics.parameters import ModelParameters
from bearing_sim_ros.physics.simulator import Simulator

CASES = {"outer race (default)": {},
         "inner race": {"defect.enabled": False, "inner_defect.enabled": True},
         "healthy": {"defect.enabled": False}}


def run(params: ModelParameters, method: str, seconds: float) -> tuple[np.ndarray, np.ndarray]:
    sim = Simulator(params, record="accel", method=method)
    chunks = [sim.advance(0.01) for _ in range(int(round(seconds / 0.01)))]
    return (np.concatenate([c.housing_accel for c in chunks]),
            np.concatenate([c.shaft_accel for c in chunks]))


def rel(a: np.ndarray, ref: np.ndarray) -> float:
    return float(np.sqrt(np.mean((a - ref) ** 2)) / np.std(ref))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seconds", type=float, default=0.1)
    a = ap.parse_args()
    print(f"# table_grid  {time.strftime('%Y-%m-%d %H:%M')}  {platform.machine()}  "
          f"cores={os.cpu_count()}  {a.seconds:g} s per run")
    print("case                   channel   1/step vs direct  2/step vs direct  1 vs 2")
    for name, upd in CASES.items():
        p = ModelParameters().with_updates(upd)
        ref = run(p, "direct", a.seconds)
        got = {}
        for g in (1, 2):
            sim_mod.GRID_PER_STEP = g
            got[g] = run(p, "linear_map", a.seconds)
        sim_mod.GRID_PER_STEP = 1
        for i, ch in enumerate(("housing", "shaft")):
            print(f"{name:22s} {ch:8s}  {rel(got[1][i], ref[i]):16.3g}  "
                  f"{rel(got[2][i], ref[i]):16.3g}  {rel(got[1][i], got[2][i]):.3g}")
    for g in (1, 2):
        sim_mod.GRID_PER_STEP = g
        best = np.inf
        for load in (110.0, 120.0, 130.0):
            t0 = time.perf_counter()
            Simulator(ModelParameters().with_updates({"radial_load": load})).tables
            best = min(best, time.perf_counter() - t0)
        print(f"tables of the default case filled, {g} grid point(s) per step: "
              f"{best * 1e3:.1f} ms (best of 3, {os.cpu_count()} threads)")
    sim_mod.GRID_PER_STEP = 1


if __name__ == "__main__":
    main()
