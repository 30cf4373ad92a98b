"""``bearing-sim run`` (``make run``): the node and the recorder for a while, then a summary."""

from __future__ import annotations

import argparse
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from ..config.files import parse_assignment
from ..errors import BearingSimError, WriteError
from .common import add_scenario_options, positive_seconds, scenario_of


def add_parser(sub) -> None:
    p = sub.add_parser("run", help="run the node and the recorder for a while, then "
                                   "summarize the bag (make run)")
    add_scenario_options(p)
    p.add_argument("--duration", type=float, default=None,
                   help="seconds to record (default 5; with --foxglove: until Ctrl-C)")
    p.add_argument("--out", help="bag directory (default bags/<scenario>_<timestamp>)")
    p.add_argument("--foxglove", nargs="?", type=_port, const=FOXGLOVE_PORT, metavar="PORT",
                   help=f"serve the stream live to Foxglove on ws://localhost:PORT (default "
                        f"{FOXGLOVE_PORT}; the node's foxglove_port; needs the extra 'live'); "
                        "Ctrl-C ends the run early")
    p.set_defaults(func=main)


#: Foxglove's usual port for a live connection
FOXGLOVE_PORT = 8765
#: seconds the recorder may take to close its bag, and the node to stop, once told to (the
#: node's own watchdog ends it after ros/runner.CLOSE_GRACE + SHUTDOWN_GRACE, 15 s)
REC_STOP, NODE_STOP = 60.0, 30.0


def stopped(proc: subprocess.Popen, timeout: float) -> str:
    """The stderr of ``proc`` once it has ended; killed (SIGKILL) if it has not within
    ``timeout`` seconds, which its last line then says."""
    try:
        return proc.communicate(timeout=timeout)[1] or ""
    except subprocess.TimeoutExpired:
        proc.kill()
        return (proc.communicate()[1] or "") + f"\n(it did not stop within {timeout:g} s: killed)"


def _port(text: str) -> int:
    try:
        port = int(text)
    except ValueError:
        port = -1
    if not 1 <= port <= 65535:
        raise argparse.ArgumentTypeError(f"--foxglove {text!r}: a port number 1..65535")
    return port


def main(args: argparse.Namespace) -> int:
    from ..offline.paths import default_bag_path
    from ..offline.readback import read_stream
    from ..offline.summary import spectral_peaks
    from ..physics.derived import derive
    from ..physics.parameters import describe_faults
    from ..procstat import cpu_seconds

    scenario = scenario_of(args)  # bad input stops us here
    duration = args.duration if args.duration is not None else (
        math.inf if args.foxglove else 5.0)
    if math.isfinite(duration) or args.duration is not None:
        positive_seconds(duration)
    model, name = scenario.model, scenario.node.scenario
    out = Path(args.out) if args.out else default_bag_path(name)
    if out.exists():
        raise BearingSimError(f"{out} exists; a bag is never overwritten: choose another --out")
    env = dict(os.environ)
    env.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    env.setdefault("ROS_DOMAIN_ID", str(100 + os.getpid() % 100))
    ros_args = [a for f in args.params for a in ("--params-file", f)]
    for text in args.set:
        key, value = parse_assignment(text)
        ros_args += ["-p", f"{key}:={value}"]
    if args.foxglove:
        from ..live.server import sdk

        sdk()  # installed, or exit 2 saying what to install, before anything starts
        ros_args += ["-p", f"foxglove_port:={args.foxglove}"]
    py = [sys.executable, "-m"]
    how_long = f"for {duration:g} s" if math.isfinite(duration) else "until Ctrl-C"
    print(f"starting bearing_sim_node and bearing_sim_recorder {how_long} "
          f"(ROS_DOMAIN_ID {env['ROS_DOMAIN_ID']}, loopback only) ...", flush=True)
    node = subprocess.Popen(py + ["bearing_sim_ros.ros.node", "--ros-args", *ros_args], env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    rec = subprocess.Popen(py + ["bearing_sim_ros.ros.recorder_node", "--ros-args", "-p",
                                 f"out:={out}", "-p", f"scenario:={name}"], env=env,
                           stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    def both_running(when: str) -> None:
        for proc, prog in ((node, "bearing_sim_node"), (rec, "bearing_sim_recorder")):
            if proc.poll() is not None:
                raise WriteError(f"{prog} exited {when}: {proc.stderr.read().strip()}")

    try:
        first = out / f"{out.name}_0.mcap"
        deadline = time.monotonic() + 120
        # the file exists as soon as the recorder starts: wait until samples flow into it
        while not (first.exists() and first.stat().st_size > 100_000):
            both_running("before samples reached the bag")
            if time.monotonic() > deadline:
                raise WriteError("no data reached the recorder within 120 s")
            time.sleep(0.1)
        time.sleep(0.5)
        if args.foxglove:
            print(f"Foxglove: open Foxglove, connect to ws://localhost:{args.foxglove} and "
                  "import foxglove/bearing_sim_layout.json (docs/interfaces.md)", flush=True)
        cpu0, t0 = cpu_seconds(node.pid), time.monotonic()
        try:
            while time.monotonic() - t0 < duration:
                time.sleep(min(0.5, max(0.0, duration - (time.monotonic() - t0))))
                both_running("while running")
        except KeyboardInterrupt:  # the terminal's SIGINT reached the node and the recorder
            print(f"\nstopped after {time.monotonic() - t0:.1f} s", flush=True)
        measured = time.monotonic() - t0
        cpu_share = (cpu_seconds(node.pid) - cpu0) / max(measured, 1e-9)
    finally:
        rec.send_signal(signal.SIGINT)
        rec_err = stopped(rec, REC_STOP)
        node.send_signal(signal.SIGTERM)
        node_err = stopped(node, NODE_STOP)
    if rec.returncode != 0:
        raise WriteError(f"the recorder failed (exit {rec.returncode}): {rec_err.strip()}")
    if node.returncode != 0:  # the bag is complete: say it, keep the recording's result
        print(f"bearing-sim: warning: bearing_sim_node did not stop cleanly (exit "
              f"{node.returncode}; the bag was closed before): {node_err.strip()[-2000:]}",
              file=sys.stderr, flush=True)
    s = read_stream(out)
    if not s.info or not len(s.widths):
        raise WriteError(f"{out} holds no complete stream (no stream_info or no samples): "
                         "the recorder stopped before it received them")
    bpfo = derive(model).kin.bpfo
    print(f"\nscenario {name}: {model.speed_rpm:g} rpm, {model.radial_load:g} N, faults: "
          f"{describe_faults(model)}; BPFO {bpfo:.2f} Hz; contact constants "
          f"'{model.contact.calibration}'")
    print(f"DAQ {s.rate:g} Hz: recorded {s.span:.2f} s, {int(s.widths.sum()):,} samples in "
          f"{len(s.widths)} blocks, {s.gaps} gaps; {len(s.impact_stamps)} impacts"
          + (f" (F_imp {s.impact_force.mean():.0f} N)" if len(s.impact_force) else ""))
    print(f"  ({measured:.1f} s were measured: the node's CPU over them; the bag "
          f"also holds the {s.span - measured:.2f} s the recorder ran before and after, "
          "from the node's first sample to the stop)")
    print(f"node: {cpu_share * 100:.0f} % of one core, i.e. {1 / max(cpu_share, 1e-9):.1f}x "
          "faster than real time; housing acceleration rms "
          f"{np.std(s.housing):.3g} m/s^2, peak {np.max(np.abs(s.housing)):.3g} m/s^2")
    if bpfo > 0:
        f_max = min(s.rate / 2, 10 * bpfo)
        peaks = spectral_peaks(s.housing, s.rate, f_max, count=5)
        print(f"strongest spectral peaks up to {f_max:.0f} Hz (10 x BPFO):")
        for f, amp in peaks:
            print(f"  {f:8.2f} Hz = {f / bpfo:5.2f} x BPFO   {amp:.4g} m/s^2")
    else:
        print("standstill: no ball passes")
    size = sum(p.stat().st_size for p in out.glob("*.mcap"))
    print(f"bag: {out} ({size / 1e6:.1f} MB, MCAP + metadata.yaml); open it with rosbags, "
          "Foxglove or ros2 bag; docs/interfaces.md decodes a block into numpy")
    return 0
