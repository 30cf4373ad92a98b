"""What a kill -9 loses, offline and live, at 640 Hz, 51.2 kHz and 2 MHz.

    ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST .venv/bin/python benchmarks/kill_loss.py

Offline: `bearing-sim record`'s generator runs in a child that prints the simulated time it
has reached; it is killed with SIGKILL after a few seconds of stream, the bag is reindexed,
and the loss is the time reached minus the span the bag holds. Live: node and recorder in
real time; the recorder is killed with SIGKILL; the loss is the kill instant minus the
receive time (log_time) of the last message the reindexed bag holds. Every second of stream
the writer finishes its chunk and fsyncs it (BagOptions.flush_interval).
"""

from __future__ import annotations

import os
import platform
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from bearing_sim_ros.bag.reader import iter_messages  # noqa: E402
from bearing_sim_ros.bag.reindex import reindex  # noqa: E402
from bearing_sim_ros.offline.readback import read_stream  # noqa: E402

RATES = (640.0, 51200.0, 2e6)
CHILD = ("import sys, pathlib\n"
         "from bearing_sim_ros.config import load_scenario\n"
         "from bearing_sim_ros.offline.record import generate\n"
         "generate(pathlib.Path(sys.argv[1]), load_scenario([], [f'daq_rate={sys.argv[2]}']),"
         " 3600.0, progress=lambda f: print(f * 3600.0, flush=True))\n")


def offline(tmp: Path, rate: float, reach: float) -> tuple[float, float]:
    bag = tmp / f"off_{int(rate)}"
    proc = subprocess.Popen([sys.executable, "-c", CHILD, str(bag), str(rate)], cwd=ROOT,
                            stdout=subprocess.PIPE, text=True)
    reached = 0.0
    while reached < reach:
        reached = float(proc.stdout.readline())
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    reindex(bag, log=lambda *_: None)
    span = read_stream(bag, max_samples=0).span
    return reached, reached - span


def live(tmp: Path, rate: float, seconds: float) -> float:
    env = {**os.environ, "ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST",
           "ROS_DOMAIN_ID": str(150 + os.getpid() % 50)}
    bag = tmp / f"live_{int(rate)}"
    node = subprocess.Popen([sys.executable, "-m", "bearing_sim_ros.ros.node", "--ros-args",
                             "-p", f"daq_rate:={rate}"], cwd=ROOT, env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    rec = subprocess.Popen([sys.executable, "-m", "bearing_sim_ros.ros.recorder_node",
                            "--ros-args", "-p", f"out:={bag}"], cwd=ROOT, env=env,
                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        first = bag / f"{bag.name}_0.mcap"
        while not (first.exists() and first.stat().st_size > 2000):
            time.sleep(0.05)
        time.sleep(seconds)
        kill_ns = time.time_ns()
        os.kill(rec.pid, signal.SIGKILL)
        rec.wait()
    finally:
        node.send_signal(signal.SIGTERM)
        node.wait(timeout=30)
    reindex(bag, log=lambda *_: None)
    last = max(msg.log_time for _, msg in iter_messages(bag))
    return (kill_ns - last) * 1e-9


def main() -> None:
    print(f"# kill_loss  {time.strftime('%Y-%m-%d %H:%M')}  {platform.machine()}  "
          f"cores={os.cpu_count()}")
    print("| DAQ rate | offline: reached (s) | offline loss (s) | live loss (s) |")
    print("|---|---|---|---|")
    tmp = Path(tempfile.mkdtemp())
    try:
        for rate in RATES:
            reached, lost = offline(tmp, rate, 6.0)
            lost_live = live(tmp, rate, 4.0)
            print(f"| {rate:g} Hz | {reached:.2f} | {lost:.3f} | {lost_live:.3f} |", flush=True)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
