"""The package's MCAP file writer (bag/mcap_file.py) against the ``mcap`` library's Writer:
the same records in the same order, so the same bytes at the same compression; the
library's reader (with its CRC checks) reads what the default level writes."""

from __future__ import annotations

import io
import random

import pytest
from mcap.reader import make_reader
from mcap.writer import CompressionType, Writer

from bearing_sim_ros.bag.mcap_file import McapFile


def _script(seed: int = 3):
    """A file's calls: two schemas, three channels (one registered after messages), a
    metadata record between messages, flushes, messages of 0 B to 300 kB (several chunks,
    one message larger than the chunk), log times out of order."""
    rng = random.Random(seed)
    calls = [("start", "ros2", "test"), ("register_schema", "a/msg/A", "ros2msg", b"int32 x"),
             ("register_schema", "b/msg/B", "ros2msg", b"float64 y\n" * 40),
             ("register_channel", "/a", "cdr", 1, {"offered_qos_profiles": "- depth: 1",
                                                   "topic_type_hash": ""}),
             ("register_channel", "/b", "cdr", 2, {})]
    t = 1_000_000_000
    for i in range(120):
        t += rng.randrange(-1000, 20_000_000)
        size = rng.choice((0, 7, 1000, 40_000, 300_000 if i == 50 else 2000))
        calls.append(("add_message", 1 + i % (2 if i < 60 else 3), t, rng.randbytes(size)
                      if i % 2 else bytes(size), t + 5, i))
        if i == 30:
            calls.append(("add_metadata", "early", {"k": "v", "ü": "é"}))
        if i == 59:
            calls.append(("register_channel", "/c", "cdr", 1, {"x": "y"}))
        if i in (10, 11, 80):
            calls.append(("flush",))
    calls += [("add_metadata", "rosbag2", {"serialized_metadata": "x: 1"}), ("finish",)]
    return calls


def _play(writer, calls) -> None:
    for name, *args in calls:
        getattr(writer, name)(*args)


@pytest.mark.parametrize("compression,level,theirs", [
    ("none", 1, CompressionType.NONE),
    ("zstd", 3, CompressionType.ZSTD),   # the library compresses at zstd's default, 3
    ("lz4", 1, CompressionType.LZ4),     # lz4 frame below level 3: its default bytes
])
def test_same_bytes_as_the_mcap_library(compression, level, theirs):
    ours, lib = io.BytesIO(), io.BytesIO()
    _play(McapFile(ours, 64 * 1024, compression, level), _script())
    _play(Writer(lib, chunk_size=64 * 1024, compression=theirs), _script())
    assert ours.getvalue() == lib.getvalue()
    ours.seek(0)
    chunks = make_reader(ours).get_summary().chunk_indexes
    assert len(chunks) >= 10 and sum(c.uncompressed_size for c in chunks) > 1_000_000


def test_default_level_reads_back_with_checked_crcs():
    out = io.BytesIO()
    calls = _script(7)
    _play(McapFile(out, 64 * 1024), calls)  # zstd at level 1
    out.seek(0)
    reader = make_reader(out, validate_crcs=True)
    summary = reader.get_summary()
    sent = [c for c in calls if c[0] == "add_message"]
    assert summary.statistics.message_count == len(sent) == 120
    assert {ci.compression for ci in summary.chunk_indexes} == {"zstd"}
    got = [(ch.id, m.log_time, m.data, m.publish_time, m.sequence)
           for _, ch, m in reader.iter_messages(log_time_order=False)]
    assert got == [tuple(c[1:]) for c in sent]
    out.seek(0)
    # the same messages in log-time order through the chunk and message indexes
    by_time = [m.log_time for _, _, m in make_reader(out).iter_messages()]
    assert by_time == sorted(c[2] for c in sent)
    assert [m.name for m in make_reader(io.BytesIO(out.getvalue())).iter_metadata()] == [
        "early", "rosbag2"]
