"""The stream contract: names relative to the node, one schema for stream_info."""

import pytest

from bearing_sim_ros.errors import StreamError
from bearing_sim_ros.stream import contract


def test_topic_names_follow_the_node():
    assert contract.ACCEL.relative == "~/accel"
    assert contract.ACCEL.absolute() == "/bearing_sim/accel"
    assert contract.IMPACTS.absolute("/plant/bearing_3") == "/plant/bearing_3/impacts"
    assert contract.DIAGNOSTICS.absolute("/plant/bearing_3") == "/diagnostics"
    assert contract.STREAM_INFO.qos.durability == "transient_local"
    assert [t.name for t in contract.RECORDED] == ["accel", "impacts", "stream_info"]


def test_stream_info_schema():
    with pytest.raises(StreamError, match="lacks"):
        contract.info_text({"sample_rate_hz": 1.0})
    with pytest.raises(StreamError, match="not JSON"):
        contract.parse_info("{oops")
    with pytest.raises(StreamError, match="parameters"):
        contract.parse_info('{"sample_rate_hz": 1.0}')
    info = contract.parse_info('{"sample_rate_hz": 12000.0, "parameters": {}}')
    assert info["sample_rate_hz"] == 12000.0
