"""~/spectrum and ~/envelope_spectrum (spectrum_period > 0; issue 28, item 5): what the
node publishes is what `bearing-sim record` writes for the same stream, byte for byte,
and both decode with rclpy as geometry_msgs/PolygonStamped whose points are the
spectrum's frequency axis and amplitudes, then the fault-frequency marks."""

import time

import pytest
from rclpy.parameter import Parameter

from bearing_sim_ros.bag.reader import iter_messages
from bearing_sim_ros.config.scenario import load_scenario
from bearing_sim_ros.offline.record import generate


@pytest.fixture
def fast_node():
    import rclpy

    from bearing_sim_ros.ros.node import BearingSimNode

    rclpy.init()
    nodes = []

    def make(**settings):
        node = BearingSimNode(parameter_overrides=[Parameter(k, value=v)
                                                   for k, v in settings.items()])
        nodes.append(node)
        return node
    yield make
    for n in nodes:
        n.close()
        n.destroy_node()
    rclpy.shutdown()


def test_the_nodes_spectra_are_the_recorded_ones(fast_node, tmp_path):
    from geometry_msgs.msg import PolygonStamped
    from rclpy.serialization import deserialize_message

    node = fast_node(daq_rate=12000.0, time_mode="fast", spectrum_period=0.5)
    got = {"spectrum": [], "envelope_spectrum": []}
    for pub, name in zip(node.channel.views._pubs, got):
        pub.publish = (lambda p, n: lambda raw: (got[n].append(raw), p(raw)))(pub.publish, name)
    while node.stream.sim.time < 3.1:
        node.channel.catch_up()
    deadline = time.monotonic() + 30
    while not got["envelope_spectrum"] and time.monotonic() < deadline:
        time.sleep(0.1)  # the view's process draws them
    node.channel.views.close()
    assert got["spectrum"] and got["envelope_spectrum"]

    sc = load_scenario(["config/default.yaml"], ["daq_rate=12000", "spectrum_period=0.5"])
    generate(tmp_path / "bag", sc, 3.0)
    recorded = {"spectrum": {}, "envelope_spectrum": {}}
    for topic, m in iter_messages(tmp_path / "bag", ["/bearing_sim/spectrum",
                                                     "/bearing_sim/envelope_spectrum"]):
        recorded[topic.rsplit("/", 1)[1]][m.publish_time] = m.data  # the window's start
    # windows ending at 1 s, 1.5 s ... 3 s
    assert sorted(recorded["spectrum"]) == [k * 500_000_000 for k in range(5)]
    for name, raws in got.items():
        for raw in raws:
            msg = deserialize_message(raw, PolygonStamped)
            t = msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec
            assert recorded[name][t] == raw, (name, t)
            z = [p.z for p in msg.polygon.points]
            assert z[0] == 0.0 and set(z) == {0.0, 1.0, 2.0, 3.0, 4.0, 5.0}
