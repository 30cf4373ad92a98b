"""What the Foxglove live server costs the node (issue 28, item 4): its CPU share with the
server off, on with no client, and on with one client subscribed to every channel (the
Node.js @foxglove/ws-protocol client of tests/live/client), alternated in one run.

    ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST .venv/bin/python benchmarks/bench_live.py \
        [--rate 2000000] [--seconds 20] [--rounds 2] [--params config/cwru_6205_ball.yaml]

Prints, per configuration and round, the node's CPU time / wall time (from /proc; its own
process and its children, the view process among them) after a warm-up, the "behind the
clock" warnings it logged, and with a client the messages per second that reached it and
the client's own CPU share; then the medians side by side and the differences against
'off'.
"""

from __future__ import annotations

import argparse
import os
import platform
import signal
import statistics
import subprocess
import sys
import time
from pathlib import Path

from bearing_sim_ros.procstat import cpu_seconds, tree_cpu_seconds

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, str(ROOT / "tests" / "live"))
from probe import Probe, available, free_port  # noqa: E402
from scenarios import add_params_argument, node_arguments  # noqa: E402

TOPICS = ["/bearing_sim/preview/accel", "/bearing_sim/preview/peak",
          "/bearing_sim/preview/impacts", "/bearing_sim/spectrum",
          "/bearing_sim/envelope_spectrum", "/bearing_sim/monitor", "/bearing_sim/stream_info",
          "/diagnostics"]


def run(files: list[str], rate: float, mode: str, seconds: float, warmup: float) -> dict:
    port = free_port()
    args = [sys.executable, "-m", "bearing_sim_ros.ros.node", "--ros-args",
            *node_arguments(files), "-p", f"daq_rate:={rate}"]
    if mode != "off":
        args += ["-p", f"foxglove_port:={port}"]
    node = subprocess.Popen(args, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            text=True)
    probe = None
    try:
        time.sleep(warmup)
        if mode == "client":
            probe = Probe(f"ws://127.0.0.1:{port}")
            probe.wait(lambda: probe.of("advertise"), 20, "channels")
            probe.send(cmd="subscribe", topics=TOPICS)
            time.sleep(2.0)  # the first window fills
        c0, p0, t0 = tree_cpu_seconds(node.pid), (cpu_seconds(probe.proc.pid) if probe
                                                  else 0.0), time.monotonic()
        n0 = len(probe.events) if probe else 0
        time.sleep(seconds)
        wall = time.monotonic() - t0
        c1 = tree_cpu_seconds(node.pid)
        own = (c1[node.pid] - c0[node.pid]) / wall
        # its children that ran throughout: the view process (multiprocessing's resource
        # tracker is one too, idle)
        kids = sum(c1[k] - c0[k] for k in c1 if k != node.pid and k in c0) / wall
        out = {"node": own + kids, "own": own, "children": kids}
        if probe is not None:
            out["client"] = (cpu_seconds(probe.proc.pid) - p0) / wall
            out["msgs"] = (len(probe.events) - n0) / wall
            out["spectra"] = sum(1 for e in probe.events[n0:] if e.get("topic") ==
                                 "/bearing_sim/spectrum") / wall
    finally:
        if probe is not None:
            probe.kill()
        node.send_signal(signal.SIGINT)
        err = node.communicate(timeout=60)[1]
    out["behind"] = err.count("behind the clock")
    return out


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--rate", type=float, default=2_000_000.0)
    p.add_argument("--seconds", type=float, default=20.0)
    p.add_argument("--warmup", type=float, default=6.0)
    p.add_argument("--rounds", type=int, default=2)
    add_params_argument(p)
    a = p.parse_args()
    why = available()
    if why:
        sys.exit(f"bench_live: the client cannot run: {why}")
    files = a.params or []
    print(f"{time.strftime('%Y-%m-%d %H:%M')}, {platform.node()}, {os.cpu_count()} cores; "
          f"{' '.join(files) or 'default scenario'} at {a.rate:g} Hz, {a.seconds:g} s per run")
    res: dict[str, list[dict]] = {"off": [], "no client": [], "client": []}
    for r in range(a.rounds):
        for mode in ("off", "no client", "client"):
            m = run(files, a.rate, mode, a.seconds, a.warmup)
            res[mode].append(m)
            extra = (f", client {m['client'] * 100:.1f} % of a core, {m['msgs']:.0f} msg/s "
                     f"({m['spectra']:.2f} spectra/s)" if "client" in m else "")
            print(f"  round {r + 1} {mode:>9}: node {m['node'] * 100:5.1f} % of a core "
                  f"(its process {m['own'] * 100:.1f}, its children {m['children'] * 100:.1f}), "
                  f"{m['behind']} 'behind the clock'{extra}", flush=True)
    med = {k: statistics.median(x["node"] for x in v) for k, v in res.items()}
    print("median node CPU: " + ", ".join(f"{k} {v * 100:.1f} %" for k, v in med.items()))
    print(f"server with no client: {(med['no client'] - med['off']) * 100:+.1f} points of a "
          f"core; with one client: {(med['client'] - med['off']) * 100:+.1f} points")


if __name__ == "__main__":
    main()
