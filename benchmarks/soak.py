"""Soak: node + recorder + monitor at 2 MHz under random runtime changes, good and bad,
pause/resume/reset and a recorder killed and restarted; then every bag checked for gaps
inside its segments.

    ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST .venv/bin/python benchmarks/soak.py \\
        [--seconds 60] [--rate 2000000] [--seed 1]

Every ~0.4 s a seeded random action: a valid parameter change (load, speed from standstill
up, defect on/off), an invalid one (out of range, NaN, an unknown name, a read-only name),
a *_cmd message (valid or not), pause then resume, reset; every ~15 s the recorder is
killed with SIGKILL and started again into a new bag. At the end: how many changes were
accepted and rejected (every bad one must be rejected), the node still running and answering,
and per bag the blocks, samples and gaps inside a segment (a segment starts at resume and
reset, announced in stream_info); the bags of a killed recorder are reindexed first.
"""

from __future__ import annotations

import argparse
import math
import os
import platform
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from bearing_sim_ros.bag.reindex import reindex  # noqa: E402
from bearing_sim_ros.offline.load import iter_blocks  # noqa: E402
from bearing_sim_ros.offline.readback import INFO, gaps_within_segments, iter_stream  # noqa: E402
from bearing_sim_ros.procstat import cpu_seconds  # noqa: E402


def start(module: str, *args: str, env: dict) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", module, "--ros-args", *args], cwd=ROOT,
                            env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            text=True)


def check_bag(bag: Path) -> dict:
    """Blocks, samples and gaps inside segments of one bag (read block by block)."""
    info = next(p for k, _, p in iter_stream(bag) if k == INFO)
    blocks = [(b.stamp_ns, len(b.rows), b.segment) for b in iter_blocks(bag)]
    gaps = gaps_within_segments(blocks, info["sample_rate_hz"])
    return {"blocks": len(blocks), "samples": sum(w for _, w, _ in blocks), "gaps": len(gaps),
            "segments": len({g for _, _, g in blocks})}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seconds", type=float, default=60.0)
    ap.add_argument("--rate", type=float, default=2e6)
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    rng = random.Random(a.seed)
    env = {**os.environ, "ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST",
           "ROS_DOMAIN_ID": str(120 + os.getpid() % 50)}
    os.environ.update(env)
    import rclpy
    from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
    from rcl_interfaces.srv import SetParameters
    from std_msgs.msg import Float64
    from std_srvs.srv import SetBool, Trigger

    tmp = Path(tempfile.mkdtemp())
    node = start("bearing_sim_ros.ros.node", "-p", f"daq_rate:={a.rate}", env=env)
    monitor = start("bearing_sim_ros.ros.monitor_node", "-p", "window:=0.5", env=env)
    bags: list[Path] = []

    def new_recorder() -> subprocess.Popen:
        bags.append(tmp / f"soak_{len(bags)}")
        return start("bearing_sim_ros.ros.recorder_node", "-p", f"out:={bags[-1]}", env=env)

    rec = new_recorder()
    rclpy.init()
    me = rclpy.create_node("soak_driver")
    setp = me.create_client(SetParameters, "/bearing_sim/set_parameters")
    pause = me.create_client(SetBool, "/bearing_sim/pause")
    reset = me.create_client(Trigger, "/bearing_sim/reset")
    speed_cmd = me.create_publisher(Float64, "/bearing_sim/speed_rpm_cmd", 10)
    load_cmd = me.create_publisher(Float64, "/bearing_sim/radial_load_cmd", 10)
    for c in (setp, pause, reset):
        assert c.wait_for_service(timeout_sec=30.0)

    def call(client, req):
        fut = client.call_async(req)
        rclpy.spin_until_future_complete(me, fut, timeout_sec=10.0)
        return fut.result()

    def set_param(name, value):
        if isinstance(value, bool):
            v = ParameterValue(type=ParameterType.PARAMETER_BOOL, bool_value=value)
        else:
            v = ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=float(value))
        return call(setp, SetParameters.Request(parameters=[Parameter(name=name, value=v)]))

    good = [lambda: ("radial_load", rng.uniform(50, 1000)),
            lambda: ("speed_rpm", rng.choice([0.0, 0.5, rng.uniform(10, 3000)])),
            lambda: ("defect.enabled", rng.random() < 0.5),
            lambda: ("defect.angle_deg", rng.uniform(-60, 60))]
    bad = [lambda: ("radial_load", -rng.uniform(1, 100)), lambda: ("radial_load", math.nan),
           lambda: ("speed_rpm", 1e9), lambda: ("defect.length", 0.05),
           lambda: ("daq_rate", 12000.0), lambda: ("formulation_x", 1.0),
           lambda: ("dt", 1e-7)]
    counts = {"good": 0, "good_accepted": 0, "bad": 0, "bad_rejected": 0, "cmd": 0,
              "pause": 0, "reset": 0, "recorder_kills": 0}
    t_end = time.monotonic() + a.seconds
    next_kill = time.monotonic() + 15.0
    cpu0, wall0 = cpu_seconds(node.pid), time.monotonic()
    try:
        while time.monotonic() < t_end:
            r = rng.random()
            if r < 0.35:
                name, value = rng.choice(good)()
                counts["good"] += 1
                res = set_param(name, value).results[0]
                counts["good_accepted"] += res.successful
                if not res.successful:
                    print(f"  a good change was refused: {name}={value}: {res.reason}")
            elif r < 0.6:
                name, value = rng.choice(bad)()
                counts["bad"] += 1
                try:
                    ok = set_param(name, value).results[0].successful
                except Exception:  # noqa: BLE001 - an undeclared name fails the whole call
                    ok = False
                counts["bad_rejected"] += not ok
                if ok:
                    print(f"  a bad change was accepted: {name}={value}")
            elif r < 0.8:
                counts["cmd"] += 1
                pub = rng.choice([speed_cmd, load_cmd])
                pub.publish(Float64(data=rng.choice([rng.uniform(0, 1500), -5.0, math.inf])))
            elif r < 0.9:
                counts["pause"] += 1
                call(pause, SetBool.Request(data=True))
                rclpy.spin_once(me, timeout_sec=rng.uniform(0.05, 0.3))
                call(pause, SetBool.Request(data=False))
            else:
                counts["reset"] += 1
                call(reset, Trigger.Request())
            if time.monotonic() > next_kill:
                os.kill(rec.pid, signal.SIGKILL)
                rec.wait()
                counts["recorder_kills"] += 1
                rec = new_recorder()
                next_kill = time.monotonic() + 15.0
            end = time.monotonic() + 0.4
            while time.monotonic() < end:
                rclpy.spin_once(me, timeout_sec=0.05)
        alive = node.poll() is None and call(pause, SetBool.Request(data=False)).success
    finally:
        node_cpu = (cpu_seconds(node.pid) - cpu0) / (time.monotonic() - wall0)
        me.destroy_node()
        rclpy.shutdown()
        rec.send_signal(signal.SIGINT)
        rec.wait(timeout=60)
        for p in (monitor, node):
            p.send_signal(signal.SIGTERM)
            p.wait(timeout=30)
    print(f"# soak  {time.strftime('%Y-%m-%d %H:%M')}  {platform.machine()}  "
          f"cores={os.cpu_count()}  {a.seconds:g} s at {a.rate:g} Hz, seed {a.seed}")
    print(f"good changes {counts['good']} (accepted {counts['good_accepted']}), bad changes "
          f"{counts['bad']} (rejected {counts['bad_rejected']}), cmd messages {counts['cmd']}, "
          f"pause/resume {counts['pause']}, resets {counts['reset']}, recorder kill -9 "
          f"{counts['recorder_kills']}; node alive and answering: {alive}; node exit "
          f"{node.returncode}; node CPU {100 * node_cpu:.0f} % of one core")
    total_gaps = 0
    for bag in bags:
        if not (bag / "metadata.yaml").exists():
            reindex(bag, log=lambda *_: None)
        r = check_bag(bag)
        total_gaps += r["gaps"]
        print(f"  {bag.name}: {r['blocks']} blocks, {r['samples']:,} samples, "
              f"{r['segments']} segments, {r['gaps']} gaps inside a segment")
    print(f"gaps inside segments, all bags: {total_gaps}")
    shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
