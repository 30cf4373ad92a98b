"""A longer RK4 step for offline generation at low DAQ rates (issue "Speed where users
wait", item 3: "a longer step there ... measure it"; docs/benchmarks.md).

    .venv/bin/python benchmarks/bench_dt.py [--seconds 1] [--rates 12800,51200,102400]

For each scenario (the default outer-race defect, healthy, the grounded housing, the inner
race) and DAQ rate: the stream's housing channel with dt = 0.5 us (the paper's, the default)
against dt = 1 and 2 us, the same seconds: the relative RMS difference, the peak ratio, and
each one's throughput (x real time, the stream alone: physics and DAQ). The DAQ's filter
removes the band where the longer step's errors sit, so the difference stays small while the
work falls with the number of steps.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from bearing_sim_ros.config.scenario import scenario_from_flat
from bearing_sim_ros.stream.sample_stream import SampleStream

SCENARIOS = {"outer race (default)": {}, "healthy": {"defect.enabled": False},
             "grounded": {"formulation": "grounded"},
             "inner race": {"defect.enabled": False, "inner_defect.enabled": True}}


def run(flat: dict, seconds: float) -> tuple[np.ndarray, float]:
    sc = scenario_from_flat(flat)
    steps = int(round(0.02 / sc.model.dt))
    warm = SampleStream(sc.model, sc.daq, max_block_samples=sc.node.max_block_samples)
    list(warm.run(0.05, steps))
    st = SampleStream(sc.model, sc.daq, max_block_samples=sc.node.max_block_samples)
    t0 = time.perf_counter()
    x = np.concatenate([b.rows["housing_accel"].astype(np.float64)
                        for bs, _ in st.run(seconds, steps) for b in bs])
    return x, seconds / (time.perf_counter() - t0)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seconds", type=float, default=1.0)
    ap.add_argument("--rates", default="12800,51200,102400")
    a = ap.parse_args()
    print(f"# bench_dt  {time.strftime('%Y-%m-%d %H:%M')}  {a.seconds:g} s per run")
    for name, upd in SCENARIOS.items():
        for rate in (float(r) for r in a.rates.split(",")):
            ref, f0 = run({**upd, "daq_rate": rate}, a.seconds)
            cells = [f"0.5 us {f0:5.1f}x"]
            for dt in (1e-6, 2e-6):
                x, f = run({**upd, "daq_rate": rate, "dt": dt}, a.seconds)
                d = x - ref
                err = np.sqrt(np.mean(d * d) / np.mean(ref * ref))
                peak = np.max(np.abs(x)) / np.max(np.abs(ref))
                cells.append(f"{dt * 1e6:g} us {f:5.1f}x ({f / f0:.1f}x) diff {err:.1e} "
                             f"peak {peak:.4f}")
            print(f"{name:22s} {rate / 1e3:6.1f} kHz: " + "; ".join(cells), flush=True)


if __name__ == "__main__":
    main()
