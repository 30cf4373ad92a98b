"""A crash at any instant leaves a bag that opens (issue 29, item 2; docs/recorder.md).

    ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST .venv/bin/python benchmarks/crash_points.py \
        [--rates 640,51200,2000000] [--instants 25] [--paths offline,live]

Kills with SIGKILL, at ``--instants`` instants per rate and path spread over four phases:

- start-up: a delay after the process starts (before its bag exists, while it writes the
  file's head, around its first messages);
- steady: within a split interval, a flush or more behind the writer;
- rollover: just after a split file appeared (split_duration SPLIT s, so the recording
  rolls over every second);
- close: a delay after the close was asked (offline: the generator reached its duration
  and finishes the files; live: SIGINT, the recorder closes).
(:func:`offline` and :func:`live` say each instant exactly.)

Offline is ``bearing-sim record``'s generator in a child that prints the simulated time it
has reached; live is ``bearing_sim_recorder`` beside a node at the rate (one node per rate,
a new recorder per instant). After each kill ``bag reindex`` runs; the bag must open in the
project's reader (every message) and in rosbags (an independent reader), with the same
count. The loss: live, the kill instant (in the close, the SIGINT's: the recording was asked
to end there, and a stopped recorder receives nothing more) back to the receive time of the
last message kept (with none kept, none had reached the writer, which puts the bag's first
message on disk at once: 0, and the time since the recorder's subscription to the blocks,
from its log, is noted); offline, the simulated time reached back to the last sample kept.
Prints every instant and, per phase and rate, the count, min, median and max of the loss;
the goal is <= 1 s everywhere.
"""

from __future__ import annotations

import argparse
import os
import platform
import shutil
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

#: split_duration of every recording here (s): several rollovers in a few seconds
SPLIT = 1.0
#: the offline recordings' length (s of simulated time)
OFFLINE_DURATION = 3.0
PHASES = ("start-up", "steady", "rollover", "close")

_CHILD = ("import sys, pathlib\n"
          "from bearing_sim_ros.bag.options import BagOptions\n"
          "from bearing_sim_ros.config.scenario import load_scenario\n"
          "from bearing_sim_ros.offline.record import generate\n"
          "d = float(sys.argv[3])\n"
          "print('start', flush=True)\n"
          "generate(pathlib.Path(sys.argv[1]), load_scenario([], [f'daq_rate={sys.argv[2]}']),"
          " d, options=BagOptions(split_duration=float(sys.argv[4])),"
          " progress=lambda f: print(f * d, flush=True))\n"
          "print('closing', flush=True)\n")


@dataclass
class Outcome:
    path: str        # offline | live
    rate: float
    phase: str
    delay: float     # s after the phase's trigger
    loss: float      # s (see the module docstring)
    messages: int    # kept, by the project's reader
    opened: bool     # both readers opened it with the same count
    note: str = ""


def plan(n: int) -> list[tuple[str, float]]:
    """n instants (phase, delay in s after the phase's trigger) spread over the phases."""
    per = [n // 4 + (1 if k < n % 4 else 0) for k in range(4)]
    spans = {"start-up": (0.0, 3.0), "steady": (0.0, 1.0), "rollover": (0.0, 0.12),
             "close": (0.0, 0.06)}
    out = []
    for phase, m in zip(PHASES, per):
        lo, hi = spans[phase]
        out += [(phase, lo + (hi - lo) * k / max(1, m - 1)) for k in range(m)]
    return out


def check_bag(bag: Path) -> tuple[int, bool, int | None, str]:
    """reindex, then (messages by the project's reader, both readers agree, last log time
    in ns or None, note)."""
    from rosbags.rosbag2 import Reader

    from bearing_sim_ros.bag.reader import iter_messages
    from bearing_sim_ros.bag.reindex import reindex
    from bearing_sim_ros.errors import BagError

    if not bag.exists():
        return 0, True, None, "no bag: killed before its directory was made"
    said: list[str] = []
    try:
        reindex(bag, log=said.append)
    except BagError as e:
        return 0, False, None, f"reindex refused: {e}"
    last, count = None, 0
    for _, msg in iter_messages(bag):
        count += 1
        last = msg.log_time if last is None else max(last, msg.log_time)
    with Reader(bag) as r:
        other = sum(1 for _ in r.messages())
    return count, other == count, last, "; ".join(s.split(":")[1].strip() for s in said)


def offline(tmp: Path, rate: float, phase: str, delay: float, k: int) -> Outcome:
    """start-up: ``delay`` s of wall time after the child starts; steady and rollover: when
    the generator has reached 1.15 + 0.8 delay s (inside the second file) and 2 + delay s
    of simulated time (just past the second rollover); close: ``delay`` s of wall time
    after it reached its duration (it is finishing the files)."""
    bag = tmp / f"off_{int(rate)}_{k}"
    proc = subprocess.Popen([sys.executable, "-c", _CHILD, str(bag), str(rate),
                             str(OFFLINE_DURATION), str(SPLIT)], cwd=ROOT,
                            stdout=subprocess.PIPE, text=True)
    reached = 0.0
    try:
        if phase == "start-up":
            time.sleep(delay)
        else:
            goal = {"steady": 1.15 + 0.8 * delay, "rollover": 2 * SPLIT + delay}.get(
                phase, OFFLINE_DURATION)
            while True:
                line = proc.stdout.readline()
                if not line:
                    break
                if line.strip() in ("start", "closing"):
                    continue
                reached = float(line)
                if reached >= goal - 1e-9:
                    break
            if phase == "close":
                time.sleep(delay)
        os.kill(proc.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass
    proc.wait()
    rest = proc.stdout.read() if proc.stdout else ""
    for line in rest.split():
        if line not in ("start", "closing"):
            reached = max(reached, float(line))
    count, opened, last, note = check_bag(bag)
    from bearing_sim_ros.offline.readback import read_stream
    span = read_stream(bag, max_samples=0).span if count else 0.0
    return Outcome("offline", rate, phase, delay, max(0.0, reached - span), count, opened,
                   note)


def _log_ns(line: str) -> int | None:
    """The time of an rclpy log line ``[INFO] [1797769219.715561120] [...]: ...`` (ns)."""
    try:
        sec, frac = line.split("] [", 2)[1].split("]")[0].split(".")
        return int(sec) * 1_000_000_000 + int(frac.ljust(9, "0")[:9])
    except (IndexError, ValueError):
        return None


def live(tmp: Path, rate: float, phase: str, delay: float, k: int, env: dict) -> Outcome:
    """start-up: ``delay`` s after the recorder starts; steady: 1.2 + delay s after it
    subscribed to the block topic (its log line; a flush behind it); rollover: ``delay``
    s after its second file appeared; close: ``delay`` s after SIGINT, sent 2 s after it
    subscribed."""
    import threading

    bag = tmp / f"live_{int(rate)}_{k}"
    rec = subprocess.Popen([sys.executable, "-m", "bearing_sim_ros.ros.recorder_node",
                            "--ros-args", "-p", f"out:={bag}", "-p",
                            f"split_duration:={SPLIT}"], cwd=ROOT, env=env,
                           stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    lines: list[str] = []
    reader = threading.Thread(target=lambda: lines.extend(iter(rec.stderr.readline, "")),
                              daemon=True)
    reader.start()
    end = time.monotonic() + 60
    stop_ns = None

    def subscribed() -> int | None:
        for line in list(lines):
            if "recording /bearing_sim/accel" in line:
                return _log_ns(line)
        return None

    def wait(until) -> None:
        while time.monotonic() < end and not until() and rec.poll() is None:
            time.sleep(0.001)

    try:
        if phase == "start-up":
            time.sleep(delay)
        elif phase == "rollover":
            wait(lambda: (bag / f"{bag.name}_1.mcap").exists())
            time.sleep(delay)
        else:
            wait(lambda: subscribed() is not None)
            if phase == "close":
                time.sleep(2.0)
                stop_ns = time.time_ns()  # the recording asked to end: nothing after is kept
                rec.send_signal(signal.SIGINT)
                time.sleep(delay)
            else:
                time.sleep(1.2 + delay)
        kill_ns = time.time_ns()
        os.kill(rec.pid, signal.SIGKILL)
    except ProcessLookupError:
        kill_ns = time.time_ns()
    rec.wait()
    reader.join(timeout=5)
    count, opened, last, note = check_bag(bag)
    # with no message kept, none had reached the writer (it puts the bag's first message on
    # disk at once: tests/bag/test_crash_head.py), so none was lost; the time since the
    # subscription is noted (DDS took that long to deliver the first)
    end_ns = kill_ns if stop_ns is None else min(kill_ns, stop_ns)
    loss = 0.0 if last is None else max(0.0, (end_ns - last) * 1e-9)
    sub = subscribed()
    if last is None and sub is not None:
        note = (f"nothing had reached the writer; subscribed {(kill_ns - sub) * 1e-9:.3f} s "
                f"before the kill") + (f"; {note}" if note else "")
    return Outcome("live", rate, phase, delay, loss, count, opened, note)


def start_node(rate: float, env: dict):
    node = subprocess.Popen([sys.executable, "-m", "bearing_sim_ros.ros.node", "--ros-args",
                             "-p", f"daq_rate:={rate}"], cwd=ROOT, env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    time.sleep(3.0)  # built and publishing
    return node


def run(rates: list[float], instants: int, paths: list[str], tmp: Path,
        show=print) -> list[Outcome]:
    env = {**os.environ, "ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST",
           "ROS_DOMAIN_ID": os.environ.get("ROS_DOMAIN_ID", str(150 + os.getpid() % 50))}
    out: list[Outcome] = []
    for rate in rates:
        if "offline" in paths:
            for k, (phase, delay) in enumerate(plan(instants)):
                out.append(offline(tmp, rate, phase, delay, k))
                show(out[-1])
        if "live" in paths:
            node = start_node(rate, env)
            try:
                for k, (phase, delay) in enumerate(plan(instants)):
                    out.append(live(tmp, rate, phase, delay, k, env))
                    show(out[-1])
            finally:
                node.send_signal(signal.SIGTERM)
                node.wait(timeout=30)
    return out


def _line(o: Outcome) -> str:
    return (f"  {o.path:7s} {o.rate:>9g} Hz  {o.phase:8s} +{o.delay * 1e3:6.0f} ms: loss "
            f"{o.loss:6.3f} s, {o.messages:6d} messages, opens: {o.opened}"
            + (f"  ({o.note})" if o.note else ""))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rates", default="640,51200,2000000")
    ap.add_argument("--instants", type=int, default=25)
    ap.add_argument("--paths", default="offline,live")
    a = ap.parse_args()
    print(f"# crash_points  {time.strftime('%Y-%m-%d %H:%M')}  {platform.machine()}  "
          f"cores={os.cpu_count()}  split every {SPLIT:g} s  {a.instants} instants per rate "
          "and path")
    tmp = Path(tempfile.mkdtemp(prefix="crash_points_"))
    try:
        got = run([float(r) for r in a.rates.split(",")], a.instants, a.paths.split(","),
                  tmp, show=lambda o: print(_line(o), flush=True))
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print("| path | rate | phase | kills | loss min / median / max (s) | bags that open |")
    print("|---|---|---|---|---|---|")
    for path in ("offline", "live"):
        for rate in sorted({o.rate for o in got}):
            for phase in PHASES:
                g = [o for o in got if (o.path, o.rate, o.phase) == (path, rate, phase)]
                if not g:
                    continue
                loss = [o.loss for o in g]
                print(f"| {path} | {rate:g} Hz | {phase} | {len(g)} | {min(loss):.3f} / "
                      f"{statistics.median(loss):.3f} / {max(loss):.3f} | "
                      f"{sum(o.opened for o in g)} of {len(g)} |")
    worst = max(o.loss for o in got)
    print(f"worst loss {worst:.3f} s (goal <= 1 s); every bag opens: "
          f"{all(o.opened for o in got)}")


if __name__ == "__main__":
    sys.path.insert(0, str(ROOT))
    main()
