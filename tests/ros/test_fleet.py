"""The bearing_fleet node (issue "Speed where users wait", item 5): several bearings in one
process, each on its own namespaced topics, each stream equal to the same bearing run
alone."""

import json
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from bearing_sim_ros.config.scenario import load_scenario
from bearing_sim_ros.stream.sample_stream import SampleStream

ROOT = Path(__file__).resolve().parents[2]
FLEET = """bearings:
  a:
    params: [{root}/config/default.yaml]
    set: {{daq_rate: 12800.0}}
  b:
    params: [{root}/config/inner_race_100N.yaml]
    set: {{daq_rate: 25600.0, speed_rpm: 1650.0}}
"""
ALONE = {"a": (["config/default.yaml"], ["daq_rate=12800"]),
         "b": (["config/inner_race_100N.yaml"], ["daq_rate=25600", "speed_rpm=1650"])}


def _alone(name, n):
    """The first n housing samples of bearing ``name`` run alone, offline."""
    files, sets = ALONE[name]
    sc = load_scenario([ROOT / f for f in files], sets)
    st = SampleStream(sc.model, sc.daq, max_block_samples=sc.node.max_block_samples,
                      origin_ns=0)
    out = []
    while sum(len(x) for x in out) < n:
        out += [b.rows["housing_accel"] for b in st.step(40000)[0]]
    return np.concatenate(out)[:n]


def test_each_bearing_of_a_fleet_equals_it_run_alone(tmp_path):
    import rclpy
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    from sensor_msgs.msg import PointCloud2
    from std_msgs.msg import String

    from bearing_sim_ros.ros.messages import decode_table, time_to_ns

    fleet = tmp_path / "fleet.yaml"
    fleet.write_text(FLEET.format(root=ROOT))
    node = subprocess.Popen([sys.executable, "-m", "bearing_sim_ros.ros.fleet_node",
                             "--ros-args", "-p", f"fleet_file:={fleet}"], cwd=ROOT,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    rclpy.init()
    me = rclpy.create_node("test_fleet")
    got = {"a": [], "b": []}
    infos = {}
    try:
        qos = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
        latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL)
        for name in got:
            me.create_subscription(PointCloud2, f"/{name}/bearing_sim/accel",
                                   lambda m, n=name: got[n].append(
                                       (time_to_ns(m.header.stamp), decode_table(m))), qos)
            me.create_subscription(String, f"/{name}/bearing_sim/stream_info",
                                   lambda m, n=name: infos.__setitem__(n, json.loads(m.data)),
                                   latched)
        end = time.monotonic() + 60.0
        while time.monotonic() < end and not all(
                sum(len(r) for _, r in got[n]) > 2 * 25600 for n in ("a", "b")):
            rclpy.spin_once(me, timeout_sec=0.05)
            assert node.poll() is None, node.stderr.read()
    finally:
        me.destroy_node()
        rclpy.shutdown()
        node.terminate()
        _, err = node.communicate(timeout=20)
    assert node.returncode == 0, err
    assert infos["a"]["sample_rate_hz"] == 12800.0 and infos["b"]["sample_rate_hz"] == 25600.0
    assert infos["b"]["parameters"]["speed_rpm"] == 1650.0
    for name, blocks in got.items():
        blocks.sort(key=lambda b: b[0])
        x = np.concatenate([r["housing_accel"] for _, r in blocks])
        assert x.size > 20000
        # the first block received may not be the first published (discovery): its sample
        # index from its stamp (stream_info's stamp rule)
        rate, origin = infos[name]["sample_rate_hz"], infos[name]["segment_origin_ns"]
        k0 = int(round((blocks[0][0] - origin) * rate / 1e9))
        assert np.array_equal(x, _alone(name, k0 + x.size)[k0:]), name


def test_a_bad_fleet_file_exits_2_naming_the_bearing(tmp_path):
    fleet = tmp_path / "fleet.yaml"
    fleet.write_text("bearings:\n  pump:\n    set: {radial_load: -1.0}\n")
    r = subprocess.run([sys.executable, "-m", "bearing_sim_ros.ros.fleet_node", "--ros-args",
                        "-p", f"fleet_file:={fleet}"], cwd=ROOT, capture_output=True,
                       text=True, timeout=120)
    assert r.returncode == 2
    assert "bearing pump" in r.stderr and "radial_load" in r.stderr
    assert "Traceback" not in r.stderr
