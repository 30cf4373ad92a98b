"""The node at a DAQ rate for a while: its CPU share, its lag, and what a subscriber gets.

    ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST .venv/bin/python benchmarks/bench_node.py \
        [--rate 2000000] [--seconds 30] [--params config/cwru_6205_outer_race.yaml ...]
        [--reference REV] [--rounds N]

Starts ``bearing_sim_node`` in its own process (real-time mode; the default scenario, then
each --params file, at --rate), a subscriber in this process, and reports for each from
one run: the node's CPU time / wall time (from /proc) beside its simulator alone's share of
a core (measured in this process just before), the lag behind the clock and the overruns
from its diagnostics (since the start and after the warm-up), the "behind the clock"
warnings it logged, and the samples per second that arrived with no gap.

With ``--reference REV`` each case's node runs from this tree, then from a git worktree of
REV (the same interpreter, PYTHONPATH set to it); ``--rounds N`` passes over the cases
alternate them N times.
"""

from __future__ import annotations

import argparse
import contextlib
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

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from scenarios import ROOT, add_params_argument, measured, node_arguments, reference_tree, scenario  # noqa: E402


def physics_share(files: list[str], seconds: float = 2.0) -> float:
    """The share of a core the scenario's simulator alone takes in real time (50 ms
    chunks, the stream's outputs: accelerations and the shaft angle its DAQ reads), in
    this process, best of three."""
    from bench_stream import physics_rtf  # noqa: E402

    sc = scenario(files)
    return 100.0 / max(physics_rtf(sc, seconds) for _ in range(3))


def run_node(files: list[str], rate: float, seconds: float, warmup: float,
             executor: str, tree: Path = ROOT) -> dict:
    """The node of the package in ``tree`` (this one, or a reference worktree)."""
    node = subprocess.Popen([sys.executable, "-m", "bearing_sim_ros.ros.node", "--ros-args",
                             *node_arguments(files),
                             "-p", f"daq_rate:={rate}", "-p", f"executor:={executor}"],
                            cwd=tree, env={**os.environ, "PYTHONPATH": str(tree)},
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    me = rclpy.create_node("bench_node_subscriber")
    got = {"samples": 0, "blocks": 0, "gaps": 0, "next": None, "first": None}
    ages: list[float] = []  # per block after the warm-up: arrival - stamp of its last sample
    diag: dict[str, str] = {}

    def on_block(msg: PointCloud2) -> None:
        stamp = time_to_ns(msg.header.stamp)
        if got["next"] is not None and abs(stamp - got["next"]) > 1:
            got["gaps"] += 1
        got["next"] = stamp + round(msg.width * 1e9 / rate)
        if got["first"] is None:
            got["first"] = time.monotonic()
        elif time.monotonic() - got["first"] > warmup:
            last = stamp + round((msg.width - 1) * 1e9 / rate)
            ages.append((time.time_ns() - last) * 1e-6)
        got["samples"] += msg.width
        got["blocks"] += 1

    sub = me.create_subscription(PointCloud2, "/bearing_sim/accel", on_block,
                                 QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE))
    me.create_subscription(DiagnosticArray, "/diagnostics", lambda m: diag.update(
        {kv.key: kv.value for st in m.status for kv in st.values}), 10)
    try:
        while got["first"] is None:
            rclpy.spin_once(me, timeout_sec=0.1)
            if node.poll() is not None:
                raise SystemExit("node exited: " + node.stderr.read())
        cpu0, wall0, samples0 = cpu_seconds(node.pid), time.monotonic(), got["samples"]
        warm = None  # the diagnostics once the warm-up is over (they come at 1 Hz)
        while time.monotonic() - wall0 < seconds:
            rclpy.spin_once(me, timeout_sec=0.05)
            if warm is None and time.monotonic() - wall0 > warmup + 1.0 and "overruns" in diag:
                warm = dict(diag)
        cpu1, wall1, samples1 = cpu_seconds(node.pid), time.monotonic(), got["samples"]
    finally:
        node.send_signal(signal.SIGTERM)
        node.wait(timeout=20)
        me.destroy_subscription(sub)
        me.destroy_node()
    wall = wall1 - wall0
    log = node.stderr.read()
    behind = [ln for ln in log.splitlines() if "behind the clock" in ln]
    return {"wall": wall, "cpu": 100 * (cpu1 - cpu0) / wall, "diag": diag, "warm": warm,
            "ages": ages, "rate_out": (samples1 - samples0) / wall, "blocks": got["blocks"],
            "gaps": got["gaps"], "behind": behind}


def report(label: str, r: dict, physics: float | None, warmup: float) -> None:
    diag, warm = r["diag"], r["warm"]
    print(f"== {label}")
    print(f"node CPU share           : {r['cpu']:.1f} % of one core"
          + (f" (its simulator alone, same run: {physics:.1f} %)" if physics is not None
             else ""))
    print(f"node real-time factor    : {diag.get('real_time_factor')} "
          "(simulated s per busy s)")
    after = (int(diag["overruns"]) - int(warm["overruns"])
             if warm is not None and "overruns" in diag else None)
    print(f"lag behind the clock     : max {float(diag.get('max_lag_s', 'nan')) * 1e3:.1f}"
          f" ms since the start (after the warm-up: "
          f"{float(warm['max_lag_s']) * 1e3 if warm else float('nan'):.1f} ms at "
          f"{warmup + 1:g} s, the last {float(diag.get('lag_s', 'nan')) * 1e3:.1f} ms),"
          f" overruns {diag.get('overruns')} (after the warm-up: {after})")
    print(f"'behind the clock' logged: {len(r['behind'])} times"
          + (f" (first: {r['behind'][0].split(']: ')[-1]})" if r["behind"] else ""))
    if r["ages"]:
        q = np.percentile(r["ages"], [50, 99, 100])
        print(f"age of a block's newest sample at the subscriber (after {warmup:g} s):"
              f" median {q[0]:.1f} ms, p99 {q[1]:.1f} ms, max {q[2]:.1f} ms "
              f"({len(r['ages'])} blocks)")
    print(f"samples delivered        : {r['rate_out']:,.0f} per s "
          f"({r['blocks']} blocks, {r['gaps']} gaps)", flush=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rate", type=float, default=2e6)
    ap.add_argument("--seconds", type=float, default=30.0)
    ap.add_argument("--warmup", type=float, default=2.0,
                    help="seconds after the first block before the ages are counted")
    ap.add_argument("--executor", default="events", help="the node's executor setting")
    ap.add_argument("--reference", metavar="REV",
                    help="a git revision whose node runs after this tree's, case by case")
    ap.add_argument("--rounds", type=int, default=1, help="passes over the cases")
    add_params_argument(ap)
    a = ap.parse_args()
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    rclpy.init()
    print(f"# bench_node  {time.strftime('%Y-%m-%d %H:%M')}  {platform.machine()}  "
          f"cores={os.cpu_count()}  rate={a.rate:g} Hz  {a.seconds:g} s  "
          f"executor={a.executor}")
    try:
        with contextlib.ExitStack() as stack:
            trees = {"": ROOT}
            if a.reference:
                trees = {" (this tree)": ROOT,
                         f" ({a.reference})": stack.enter_context(reference_tree(a.reference))}
            for _ in range(a.rounds):
                for label, files in measured(a):
                    physics = physics_share(files)
                    for name, tree in trees.items():
                        report(label + name, run_node(files, a.rate, a.seconds, a.warmup,
                                                      a.executor, tree),
                               physics if tree == ROOT else None, a.warmup)
    finally:
        rclpy.shutdown()


if __name__ == "__main__":
    main()
