"""Lossless recording under load: node at 2 MHz + recorder, checked inside the bag.

    ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST .venv/bin/python benchmarks/bench_recorder.py \
        [--seconds 60] [--rate 2000000] [--out /tmp/bench_bag]

Starts bearing_sim_node (real time) and bearing_sim_recorder in two processes, records
for SECONDS, stops the recorder with SIGINT, then reads the bag back: the samples must
be continuous (every block starts where the previous ended) and complete. Reports the
recorder's and the node's CPU share over the run, and the offline generator's
real-time factor on the same scenario.
"""

from __future__ import annotations

import argparse
import os
import platform
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from bearing_sim_ros.config.scenario import Scenario
from bearing_sim_ros.config.settings import NodeSettings
from bearing_sim_ros.daq.parameters import DaqParameters
from bearing_sim_ros.offline.readback import read_stream
from bearing_sim_ros.offline.record import generate
from bearing_sim_ros.physics.parameters import ModelParameters
from bearing_sim_ros.procstat import cpu_seconds

ROOT = Path(__file__).resolve().parents[1]


def block_stamps(bag: Path) -> tuple[np.ndarray, np.ndarray]:
    s = read_stream(bag, max_samples=0)
    return s.stamps, s.widths


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seconds", type=float, default=60.0)
    ap.add_argument("--rate", type=float, default=2e6)
    ap.add_argument("--out", default="/tmp/bench_recorder_bag")
    a = ap.parse_args()
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    out = Path(a.out)
    shutil.rmtree(out, ignore_errors=True)
    node = subprocess.Popen([sys.executable, "-m", "bearing_sim_ros.ros.node", "--ros-args",
                             "-p", f"daq_rate:={a.rate}"], cwd=ROOT, stderr=subprocess.DEVNULL)
    rec = subprocess.Popen([sys.executable, "-m", "bearing_sim_ros.ros.recorder_node",
                            "--ros-args", "-p", f"out:={out}"], cwd=ROOT,
                           stderr=subprocess.DEVNULL)
    while not (out / f"{out.name}_0.mcap").exists():
        time.sleep(0.1)
    time.sleep(1.0)
    c_rec, c_node, t0 = cpu_seconds(rec.pid), cpu_seconds(node.pid), time.monotonic()
    time.sleep(a.seconds)
    c_rec1, c_node1, t1 = cpu_seconds(rec.pid), cpu_seconds(node.pid), time.monotonic()
    rec.send_signal(signal.SIGINT)
    rec.wait(timeout=60)
    node.send_signal(signal.SIGTERM)
    node.wait(timeout=30)
    stamps, widths = block_stamps(out)
    gaps = int(np.sum(np.abs(np.diff(stamps) - np.round(widths[:-1] * 1e9 / a.rate)) > 1))
    span = (stamps[-1] - stamps[0]) * 1e-9 + widths[-1] / a.rate
    wall = t1 - t0
    t_gen = time.perf_counter()
    gen_s = 5.0
    generate(out.with_name(out.name + "_offline"),
             Scenario(ModelParameters(), DaqParameters(daq_rate=a.rate), NodeSettings()), gen_s)
    gen_rtf = gen_s / (time.perf_counter() - t_gen)
    shutil.rmtree(out.with_name(out.name + "_offline"), ignore_errors=True)
    size = sum(f.stat().st_size for f in out.glob("*.mcap"))
    print(f"# bench_recorder  {time.strftime('%Y-%m-%d %H:%M')}  {platform.machine()}  "
          f"cores={os.cpu_count()}  rate={a.rate:g} Hz")
    print(f"recorded span           : {span:.2f} s in {len(stamps)} blocks, "
          f"{int(widths.sum()):,} samples, {gaps} gaps, {size / 1e6:.0f} MB (zstd)")
    print(f"complete                : {int(widths.sum()) == round(span * a.rate)}")
    print(f"recorder CPU share      : {100 * (c_rec1 - c_rec) / wall:.1f} % of one core")
    print(f"node CPU share          : {100 * (c_node1 - c_node) / wall:.1f} % of one core")
    print(f"offline generator       : {gen_rtf:.1f}x real time ({a.rate:g} Hz, zstd, 5 s)")


if __name__ == "__main__":
    main()
