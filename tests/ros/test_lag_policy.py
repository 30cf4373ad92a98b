"""What a real-time node does behind the clock (NodeSettings.lag_policy; issue 27, item 4):
'catch_up' owes every step and publishes them all, stamps continuous; 'skip' starts a new
segment at now once the lag passes max_lag, the gap in ~/stream_info and on /diagnostics.
The node runs in this process on a clock the test moves (a stall of one second between two
ticks, as a slow machine or a suspended process gives)."""

import json

import pytest
from diagnostic_msgs.msg import DiagnosticStatus
from rclpy.parameter import Parameter

CHUNK_NS = 20_000_000  # the default chunk_period


@pytest.fixture
def node_on_a_clock():
    import rclpy

    from bearing_sim_ros.ros.node import BearingSimNode

    rclpy.init()
    made = []

    def make(**settings):
        overrides = [Parameter(k, value=v) for k, v in settings.items()]
        node = BearingSimNode(parameter_overrides=overrides)
        made.append(node)
        clock = {"ns": node.stream.origin_ns}
        node.channel._now_ns = lambda: clock["ns"]
        published, infos = [], []
        pub = node.channel._pub_accel.publish
        node.channel._pub_accel.publish = lambda m: (published.append(m), pub(m))
        info = node.channel._pub_info.publish
        node.channel._pub_info.publish = lambda m: (infos.append(json.loads(m.data)), info(m))

        def tick(ns=CHUNK_NS):
            clock["ns"] += ns
            node.channel.catch_up()
        return node, tick, published, infos
    try:
        yield make
    finally:
        for node in made:
            node.destroy_node()
        rclpy.shutdown()


def _stamps(published, rate):
    """(stamp of each block, stamp its successor must have within a segment) in ns."""
    out = []
    for m in published:
        t = m.header.stamp.sec * 1_000_000_000 + m.header.stamp.nanosec
        out.append((t, t + round(m.width * 1e9 / rate)))
    return out


def test_catch_up_publishes_every_owed_sample_with_continuous_stamps(node_on_a_clock):
    node, tick, published, infos = node_on_a_clock(daq_rate=12000.0)
    for _ in range(5):
        tick()
    tick(1_000_000_000)  # a one-second stall
    tick()
    ch, st = node.channel, node.stream
    assert st.segment == 1 and st.gaps == 0 and st.last_gap is None
    # a second owed at once (an overrun), all of it simulated and published: the lag on
    # this clock, which stands while the node works, is nothing after the tick
    assert ch.stats["overruns"] == 1
    assert ch.stats["simulated"] == pytest.approx(1.12 + st.lookahead_steps * 5e-7, abs=1e-9)
    assert ch.lag(ch._now_ns()) < 1e-9
    s = _stamps(published, 12000.0)
    # every block starts where the previous ended (tolerance 1 ns: the stamp rounding)
    assert all(abs(b[0] - a[1]) <= 1 for a, b in zip(s, s[1:]))
    status = ch.status("bearing_sim")
    assert dict((v.key, v.value) for v in status.values)["gaps"] == "0"


def test_skip_starts_a_new_segment_at_now_and_announces_the_gap(node_on_a_clock):
    node, tick, published, infos = node_on_a_clock(daq_rate=12000.0, lag_policy="skip",
                                                   max_lag=0.2)
    for _ in range(5):
        tick()
    ch, st = node.channel, node.stream
    assert st.segment == 1 and ch.status("x").level == DiagnosticStatus.OK
    before = len(published)
    next_stamp = st.stamp_ns(st.virtual_daq.n_out)
    tick(1_000_000_000)
    now = ch._now_ns()
    assert st.segment == 2 and st.gaps == 1
    gap = st.last_gap
    assert gap["segment"] == 2 and gap["from_ns"] == next_stamp and gap["to_ns"] == now
    assert gap["gap_s"] == pytest.approx((now - next_stamp) * 1e-9)
    assert 0.9 < gap["lag_s"] < 1.1 and 0.9 < gap["gap_s"] < 1.1
    # the first block after the gap is stamped now, the lag is within a chunk again
    first = published[before]
    assert first.header.stamp.sec * 1_000_000_000 + first.header.stamp.nanosec == now
    assert ch.lag(now) < CHUNK_NS * 1e-9
    # announced: stream_info (segment 2, its gap) and /diagnostics (WARN, the counts)
    assert infos[-1]["segment"] == 2 and infos[-1]["gaps"] == 1
    assert infos[-1]["last_gap"]["to_ns"] == now
    status = ch.status("bearing_sim")
    values = dict((v.key, v.value) for v in status.values)
    assert status.level == DiagnosticStatus.WARN and "skipped ahead 1 times" in status.message
    assert values["gaps"] == "1" and values["lag_policy"] == "skip"
    assert float(values["skipped_s"]) == pytest.approx(gap["gap_s"], abs=1e-6)
    # within a segment the stamps stay continuous
    for _ in range(3):
        tick()
    s = _stamps(published[before:], 12000.0)
    assert all(abs(b[0] - a[1]) <= 1 for a, b in zip(s, s[1:]))
    # a lag below max_lag is caught up, not skipped
    tick(100_000_000)
    assert st.segment == 2 and st.gaps == 1


def test_skip_policy_after_reset_forgets_the_gap(node_on_a_clock):
    node, tick, published, infos = node_on_a_clock(lag_policy="skip", max_lag=0.1,
                                                   daq_rate=12000.0)
    tick()
    tick(500_000_000)
    assert node.stream.gaps == 1
    node.channel.start_segment(reset=True)
    assert node.stream.gaps == 0 and node.stream.last_gap is None
    assert node.channel.status("x").level == DiagnosticStatus.OK
    assert infos[-1]["gaps"] == 0 and infos[-1]["last_gap"] is None
