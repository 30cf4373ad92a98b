"""A separate-process subscriber for the node tests: records what arrives, then saves it.

    python tests/ros/listener.py OUT.npz SECONDS [--wait-samples N]

Records for SECONDS from the first block. Saves every block's stamp (ns) and width, all
samples (housing, shaft, n_lz), every impact (stamp, ball, force), the last stream_info
JSON and the diagnostics values.
"""

import json
import sys
import time

import numpy as np
import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import PointCloud2
from std_msgs.msg import String

from bearing_sim_ros.ros.messages import decode_table, time_to_ns


def main() -> None:
    out, seconds = sys.argv[1], float(sys.argv[2])
    rclpy.init()
    node = rclpy.create_node("test_listener")
    stamps, widths, h, s, n, imp_t, imp_ball, imp_f = [], [], [], [], [], [], [], []
    info, diags = [], []

    def on_block(msg):
        rows = decode_table(msg)
        stamps.append(time_to_ns(msg.header.stamp))
        widths.append(msg.width)
        h.append(rows["housing_accel"].copy())
        s.append(rows["shaft_accel"].copy())
        n.append(rows["n_lz"].copy())

    def on_impact(msg):
        rows = decode_table(msg)
        imp_t.append(time_to_ns(msg.header.stamp))
        imp_ball.append(int(rows["ball"][0]))
        imp_f.append(float(rows["force"][0]))

    qos = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
    node.create_subscription(PointCloud2, "/bearing_sim/accel", on_block, qos)
    node.create_subscription(PointCloud2, "/bearing_sim/impacts", on_impact, qos)
    node.create_subscription(String, "/bearing_sim/stream_info", lambda m: info.append(m.data),
                             QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                                        durability=DurabilityPolicy.TRANSIENT_LOCAL))
    node.create_subscription(DiagnosticArray, "/diagnostics", lambda m: diags.append(
        {kv.key: kv.value for st in m.status for kv in st.values}), 10)
    print("listening", flush=True)
    give_up = time.monotonic() + 30.0  # discovery
    while not stamps and time.monotonic() < give_up:
        rclpy.spin_once(node, timeout_sec=0.05)
    end = time.monotonic() + seconds  # then record for ``seconds`` from the first block
    while time.monotonic() < end:
        rclpy.spin_once(node, timeout_sec=0.05)
    def cat(a, dt):
        return np.concatenate(a) if a else np.zeros(0, dtype=dt)

    np.savez(out, stamps=np.array(stamps, dtype=np.int64), widths=np.array(widths),
             housing=cat(h, np.float32), shaft=cat(s, np.float32), n_lz=cat(n, np.uint8),
             impact_t=np.array(imp_t, dtype=np.int64), impact_ball=np.array(imp_ball),
             impact_force=np.array(imp_f), info=np.array(json.dumps(info)),
             diags=np.array(json.dumps(diags)))
    node.destroy_node()
    rclpy.shutdown()


if __name__ == "__main__":
    main()
