"""The node at a DAQ rate for a while: its CPU share, its lag, and what a subscriber gets.

    ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST .venv/bin/python benchmarks/bench_node.py \
        [--rate 2000000] [--seconds 30]

Starts ``bearing_sim_node`` in its own process (default scenario, real-time mode), a
subscriber in this process, and reports from one run: the node's CPU time / wall time
(from /proc), the maximum lag behind the clock and the overruns from its diagnostics,
and the samples per second that arrived with no gap.
"""

from __future__ import annotations

import argparse
import os
import platform
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import PointCloud2

from bearing_sim_ros.procstat import cpu_seconds
from bearing_sim_ros.ros.messages import time_to_ns

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rate", type=float, default=2e6)
    ap.add_argument("--seconds", type=float, default=30.0)
    ap.add_argument("--warmup", type=float, default=2.0,
                    help="seconds after the first block before the ages are counted")
    ap.add_argument("--executor", default="events", help="the node's executor setting")
    a = ap.parse_args()
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    node = subprocess.Popen([sys.executable, "-m", "bearing_sim_ros.ros.node", "--ros-args",
                             "-p", f"daq_rate:={a.rate}", "-p", f"executor:={a.executor}"],
                            cwd=ROOT,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    rclpy.init()
    me = rclpy.create_node("bench_node_subscriber")
    got = {"samples": 0, "blocks": 0, "gaps": 0, "next": None, "first": None}
    ages: list[float] = []  # per block after the warm-up: arrival - stamp of its last sample
    diag: dict[str, str] = {}
    rate = a.rate

    def on_block(msg: PointCloud2) -> None:
        stamp = time_to_ns(msg.header.stamp)
        if got["next"] is not None and abs(stamp - got["next"]) > 1:
            got["gaps"] += 1
        got["next"] = stamp + round(msg.width * 1e9 / rate)
        if got["first"] is None:
            got["first"] = time.monotonic()
        elif time.monotonic() - got["first"] > a.warmup:
            last = stamp + round((msg.width - 1) * 1e9 / rate)
            ages.append((time.time_ns() - last) * 1e-6)
        got["samples"] += msg.width
        got["blocks"] += 1

    me.create_subscription(PointCloud2, "/bearing_sim/accel", on_block,
                           QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE))
    me.create_subscription(DiagnosticArray, "/diagnostics", lambda m: diag.update(
        {kv.key: kv.value for st in m.status for kv in st.values}), 10)
    while got["first"] is None:
        rclpy.spin_once(me, timeout_sec=0.1)
        if node.poll() is not None:
            raise SystemExit("node exited: " + node.stderr.read())
    cpu0, wall0, samples0 = cpu_seconds(node.pid), time.monotonic(), got["samples"]
    warm = None  # the diagnostics' overruns once the warm-up is over (they come at 1 Hz)
    while time.monotonic() - wall0 < a.seconds:
        rclpy.spin_once(me, timeout_sec=0.05)
        if warm is None and time.monotonic() - wall0 > a.warmup + 1.0 and "overruns" in diag:
            warm = int(diag["overruns"])
    cpu1, wall1, samples1 = cpu_seconds(node.pid), time.monotonic(), got["samples"]
    node.send_signal(signal.SIGTERM)
    node.wait(timeout=20)
    me.destroy_node()
    rclpy.shutdown()
    wall = wall1 - wall0
    print(f"# bench_node  {time.strftime('%Y-%m-%d %H:%M')}  {platform.machine()}  "
          f"cores={os.cpu_count()}  rate={rate:g} Hz  {wall:.1f} s  executor={a.executor}")
    print(f"node CPU share           : {100 * (cpu1 - cpu0) / wall:.1f} % of one core")
    print(f"node real-time factor    : {diag.get('real_time_factor')} (simulated s per busy s)")
    after = int(diag["overruns"]) - warm if warm is not None and "overruns" in diag else None
    print(f"max lag behind the clock : {float(diag.get('max_lag_s', 'nan')) * 1e3:.1f} ms, "
          f"overruns {diag.get('overruns')} (since the start; after the warm-up: {after})")
    if ages:
        q = np.percentile(ages, [50, 99, 100])
        print(f"age of a block's newest sample at the subscriber (after {a.warmup:g} s): "
              f"median {q[0]:.1f} ms, p99 {q[1]:.1f} ms, max {q[2]:.1f} ms "
              f"({len(ages)} blocks; one chunk is 20 ms)")
    print(f"samples delivered        : {(samples1 - samples0) / wall:,.0f} per s "
          f"({got['blocks']} blocks, {got['gaps']} gaps)")


if __name__ == "__main__":
    main()
