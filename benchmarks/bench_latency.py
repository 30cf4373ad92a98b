"""Command latency: from a speed or load command to the stream (issue "Speed where users
wait", item 6; docs/benchmarks.md).

    ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST .venv/bin/python benchmarks/bench_latency.py \
        [--rate 51200] [--commands 20] [--chunk-period 0.02]

Starts ``bearing_sim_node`` (real time) in its own process and sends, every 0.3-0.5 s
(seeded), alternately ``~/speed_rpm_cmd``, ``~/radial_load_cmd`` and a SetParameters
request with a new value. For each: the time from sending to the stream_info that carries
the value (the change applied), to the first /accel block whose samples reach past
the send time (the stream at the command's instant delivered), and to the first block whose
samples reach past the instant the value took effect (stream_info's parameters_since_ns:
samples computed with the new value); and on the samples' clock, how long after the send
the change is in effect (parameters_since_ns minus the send's stamp: the sample it starts
at). Prints the distribution (min, median, max) and each command's figures.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")

import rclpy  # noqa: E402
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue  # noqa: E402
from rcl_interfaces.srv import SetParameters  # noqa: E402
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy  # noqa: E402
from sensor_msgs.msg import PointCloud2  # noqa: E402
from std_msgs.msg import Float64, String  # noqa: E402

from bearing_sim_ros.ros.messages import time_to_ns  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rate", type=float, default=51200.0)
    ap.add_argument("--commands", type=int, default=20)
    ap.add_argument("--chunk-period", type=float, default=0.02)
    a = ap.parse_args()
    node = subprocess.Popen([sys.executable, "-m", "bearing_sim_ros.ros.node", "--ros-args",
                             "-p", f"daq_rate:={a.rate}", "-p",
                             f"chunk_period:={a.chunk_period}"], cwd=ROOT,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    rclpy.init()
    me = rclpy.create_node("bench_latency")
    infos: list[tuple[float, dict, int]] = []  # (arrival, parameters, parameters_since_ns)
    blocks: list[tuple[float, int]] = []  # (arrival, stamp of the block's end)
    rate = a.rate

    def on_block(msg: PointCloud2) -> None:
        end = time_to_ns(msg.header.stamp) + round(msg.width * 1e9 / rate)
        blocks.append((time.monotonic(), end))

    me.create_subscription(PointCloud2, "/bearing_sim/accel", on_block,
                           QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE))
    latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)
    me.create_subscription(String, "/bearing_sim/stream_info", lambda m: infos.append(
        (time.monotonic(), json.loads(m.data)["parameters"],
         json.loads(m.data)["parameters_since_ns"])), latched)
    speed = me.create_publisher(Float64, "/bearing_sim/speed_rpm_cmd", 10)
    load = me.create_publisher(Float64, "/bearing_sim/radial_load_cmd", 10)
    setp = me.create_client(SetParameters, "/bearing_sim/set_parameters")

    def spin(seconds, until=None):
        end = time.monotonic() + seconds
        while time.monotonic() < end and not (until and until()):
            rclpy.spin_once(me, timeout_sec=0.002)

    spin(30.0, until=lambda: len(blocks) > 20 and setp.service_is_ready())
    if not blocks:
        raise SystemExit("no stream: " + (node.stderr.read() if node.poll() is not None else ""))
    rng = random.Random(1)
    rows = []
    for i in range(a.commands):
        spin(rng.uniform(0.3, 0.5))
        kind = ("speed_rpm_cmd", "radial_load_cmd", "SetParameters")[i % 3]
        name = "radial_load" if kind == "radial_load_cmd" else "speed_rpm"
        value = (1500.0 + 10 * (i + 1)) if name == "speed_rpm" else (1000.0 + 10 * (i + 1))
        n_info, n_blocks = len(infos), len(blocks)
        t_send = time.monotonic()
        stamp_send = me.get_clock().now().nanoseconds
        if kind == "speed_rpm_cmd":
            speed.publish(Float64(data=value))
        elif kind == "radial_load_cmd":
            load.publish(Float64(data=value))
        else:
            setp.call_async(SetParameters.Request(parameters=[Parameter(
                name="speed_rpm", value=ParameterValue(type=ParameterType.PARAMETER_DOUBLE,
                                                       double_value=value))]))

        def info():
            return next(((t, c) for t, p, c in infos[n_info:] if p.get(name) == value), None)

        def after(stamp, strict=False):
            """Arrival of the first block with a sample at or past ``stamp`` (strict: past
            the block whose end, one sample period after its last sample, is ``stamp``)."""
            return next((t for t, end in blocks[n_blocks:]
                         if end > stamp or (end == stamp and not strict)), None)

        def done():
            i = info()
            return (i is not None and after(stamp_send) is not None
                    and after(i[1], strict=True) is not None)

        spin(2.0, until=done)
        t_info, c_info = info() or (float("nan"), stamp_send)
        t_data = after(stamp_send) or float("nan")
        t_new = after(c_info, strict=True) or float("nan")  # a sample from the change on
        rows.append((kind, value, (t_info - t_send) * 1e3, (t_data - t_send) * 1e3,
                     (t_new - t_send) * 1e3, (c_info - stamp_send) * 1e-6))
    node.send_signal(signal.SIGTERM)
    node.wait(timeout=20)
    me.destroy_node()
    rclpy.shutdown()
    print(f"# bench_latency  {time.strftime('%Y-%m-%d %H:%M')}  {platform.machine()}  "
          f"cores={os.cpu_count()}  rate={rate:g} Hz  chunk {a.chunk_period * 1e3:g} ms")
    for kind, value, li, ld, ln, le in rows:
        print(f"  {kind:16s} {value:8.1f}: in effect in the samples {le:5.1f} ms after it was "
              f"sent, applied after {li:6.1f} ms, stream at the command delivered after "
              f"{ld:6.1f} ms, samples of the new value after {ln:6.1f} ms")
    for col, label in ((5, "in effect (sample time)"), (2, "applied (stream_info)"),
                       (3, "stream delivered"), (4, "new-value samples")):
        v = sorted(r[col] for r in rows)
        print(f"{label:24s}: min {v[0]:.1f} ms, median {v[len(v) // 2]:.1f} ms, "
              f"max {v[-1]:.1f} ms over {len(v)} commands")


if __name__ == "__main__":
    main()
