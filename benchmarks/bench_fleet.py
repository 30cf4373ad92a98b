"""How many virtual bearings one core keeps in real time (issue "Speed where users wait",
item 5; docs/benchmarks.md).

    ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST .venv/bin/python benchmarks/bench_fleet.py \
        [--rate 51200] [--counts 1,4,8,12,16] [--seconds 10] [--params FILE ...]

For the default scenario, then each --params file, and each count N: a fleet file of N
bearings (the scenario, bearing i at its speed + 10 i rpm, each its own tables),
``bearing_fleet_node`` in its own process (one
thread: one core), nobody subscribed; after 3 s of warm-up, its CPU share over SECONDS
(from /proc) and, from /diagnostics, every bearing's lag at the end and the overruns during
the run. N is kept in real time when the lag at the end stays within two chunks. Beside
it, one bearing's simulator alone (the stream's outputs) in this process: its share of a
core.
"""

from __future__ import annotations

import argparse
import os
import platform
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")

import rclpy  # noqa: E402
from diagnostic_msgs.msg import DiagnosticArray  # noqa: E402

from bearing_sim_ros.procstat import cpu_seconds  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_stream import physics_rtf  # noqa: E402
from scenarios import add_params_argument, measured, scenario  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def fleet_file(path: Path, n: int, rate: float, files: list[str] = (),
               base_rpm: float = 1500.0) -> None:
    params = "[" + ", ".join(str(Path(f).resolve()) for f in files) + "]"
    lines = ["bearings:"]
    for i in range(n):
        lines += [f"  b{i}:", f"    params: {params}",
                  f"    set: {{speed_rpm: {base_rpm + 10 * i}, daq_rate: {rate}}}"]
    path.write_text("\n".join(lines) + "\n")


def measure(n: int, rate: float, seconds: float, me, files: list[str] = ()
            ) -> tuple[float, float, int]:
    base = scenario(list(files)).model.speed_rpm if files else 1500.0
    with tempfile.TemporaryDirectory() as d:
        f = Path(d) / "fleet.yaml"
        fleet_file(f, n, rate, files, base)
        node = subprocess.Popen([sys.executable, "-m", "bearing_sim_ros.ros.fleet_node",
                                 "--ros-args", "-p", f"fleet_file:={f}"], cwd=ROOT,
                                stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        diag: dict[str, dict[str, str]] = {}
        sub = me.create_subscription(DiagnosticArray, "/diagnostics", lambda m: diag.update(
            {st.name: {kv.key: kv.value for kv in st.values} for st in m.status}), 10)

        def spin(t):
            end = time.monotonic() + t
            while time.monotonic() < end:
                rclpy.spin_once(me, timeout_sec=0.05)
                if node.poll() is not None:
                    raise SystemExit("fleet node exited: " + node.stderr.read())

        spin(3.0)
        while len(diag) < n:
            spin(0.5)
        over0 = sum(int(v["overruns"]) for v in diag.values())
        cpu0, wall0 = cpu_seconds(node.pid), time.monotonic()
        spin(seconds)
        cpu1, wall1 = cpu_seconds(node.pid), time.monotonic()
        spin(1.1)  # the next diagnostics
        lag = max(float(v["lag_s"]) for v in diag.values())
        over = sum(int(v["overruns"]) for v in diag.values()) - over0
        node.send_signal(signal.SIGTERM)
        node.wait(timeout=30)
        me.destroy_subscription(sub)
    return 100 * (cpu1 - cpu0) / (wall1 - wall0), lag, over


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rate", type=float, default=51200.0)
    ap.add_argument("--counts", default="1,4,8,12,16")
    ap.add_argument("--seconds", type=float, default=10.0)
    add_params_argument(ap)
    a = ap.parse_args()
    rclpy.init()
    me = rclpy.create_node("bench_fleet")
    print(f"# bench_fleet  {time.strftime('%Y-%m-%d %H:%M')}  {platform.machine()}  "
          f"cores={os.cpu_count()}  rate={a.rate:g} Hz  {a.seconds:g} s per count")
    for label, files in measured(a):
        physics = 100.0 / max(physics_rtf(scenario(files, f"daq_rate={a.rate}"), 2.0)
                              for _ in range(3))
        print(f"== {label}: one bearing's simulator alone {physics:.1f} % of a core (same run)")
        kept = 0
        for n in (int(c) for c in a.counts.split(",")):
            cpu, lag, over = measure(n, a.rate, a.seconds, me, files)
            ok = lag <= 0.04
            kept = n if ok else kept
            print(f"  {n:3d} bearings: {cpu:5.1f} % of one core, lag at the end "
                  f"{lag * 1e3:7.1f} ms, overruns {over}: {'real time' if ok else 'behind'}",
                  flush=True)
        print(f"one core keeps {kept} bearings of {label} at {a.rate:g} Hz in real time "
              "(of those tried)")
    me.destroy_node()
    rclpy.shutdown()


if __name__ == "__main__":
    main()
