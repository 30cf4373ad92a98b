"""Bags: round trips through two independent readers (mcap and rosbags), rosbag2
conventions, crash recovery, refusals and write errors."""

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml
from mcap.reader import make_reader

from bearing_sim_ros.bag import cdr
from bearing_sim_ros.bag import writer as bag_module
from bearing_sim_ros.bag.options import BagOptions
from bearing_sim_ros.bag.pointfields import table_dtype
from bearing_sim_ros.bag.reindex import reindex
from bearing_sim_ros.bag.writer import BagWriter, TopicInfo
from bearing_sim_ros.config.scenario import Scenario
from bearing_sim_ros.config.settings import NodeSettings
from bearing_sim_ros.daq.parameters import DaqParameters
from bearing_sim_ros.errors import BagError
from bearing_sim_ros.offline.record import ACCEL, IMPACTS, INFO, generate
from bearing_sim_ros.physics.parameters import ModelParameters
from bearing_sim_ros.stream.sample_stream import SampleStream

ROOT = Path(__file__).resolve().parents[2]


def scenario(model=None, **daq):
    """A Scenario of the given model parameters and DAQ settings, default node settings."""
    return Scenario(model or ModelParameters(), DaqParameters(**daq), NodeSettings())


def expected_tables(rate, duration, chunk_period=0.02):
    """The stream the generator should have written, computed directly."""
    model = ModelParameters()
    s = SampleStream(model, DaqParameters(daq_rate=rate), origin_ns=0)
    blocks, impacts = [], []
    target = int(round(duration / model.dt)) + s.lookahead_steps
    steps = int(round(chunk_period / model.dt))
    while s.sim.step_index < target:
        b, i = s.step(min(steps, target - s.sim.step_index))
        blocks += b
        impacts += i
    return blocks, impacts


def read_mcap(bag):
    """{topic: [(log_time, publish_time, decoded)]} via the mcap reader, file by file."""
    import importlib

    from rclpy.serialization import deserialize_message
    out = {}
    meta = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    for name in meta["relative_file_paths"]:
        with open(bag / name, "rb") as fh:
            reader = make_reader(fh)
            header = reader.get_header()
            assert header.profile == "ros2"
            for schema, channel, message in reader.iter_messages():
                assert schema.encoding == "ros2msg" and channel.message_encoding == "cdr"
                pkg, sub, name = schema.name.split("/")
                cls = getattr(importlib.import_module(f"{pkg}.{sub}"), name)
                out.setdefault(channel.topic, []).append(
                    (message.log_time, message.publish_time,
                     deserialize_message(message.data, cls)))
    return out, meta


def rows_of(msg):
    dtype = table_dtype([(f.name, f.offset, f.datatype, f.count) for f in msg.fields],
                        msg.point_step)
    return np.frombuffer(bytes(msg.data), dtype=dtype, count=msg.width)


def stamp(msg):
    return msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec


@pytest.mark.parametrize("compression", ["zstd", "lz4", "none"])
@pytest.mark.parametrize("split", [{}, {"split_size": 2 * 1024 * 1024}, {"split_duration": 0.3}])
def test_round_trip_mcap_and_rosbags(tmp_path, compression, split):
    from rosbags.rosbag2 import Reader
    from rosbags.typesys import Stores, get_typestore

    rate, duration = (2e6, 0.4) if "split_size" in split else (51200.0, 1.0)
    out = tmp_path / "bag"
    generate(out, scenario(daq_rate=rate), duration,
             options=BagOptions(compression=compression, chunk_size=256 * 1024, **split))
    blocks, impacts = expected_tables(rate, duration)
    got, meta = read_mcap(out)
    if split:
        assert len(meta["relative_file_paths"]) > 1
    # every message, byte for byte in content, through the mcap reader
    assert [stamp(m) for _, _, m in got[ACCEL]] == [b.stamp_ns for b in blocks]
    for (log, pub, m), b in zip(got[ACCEL], blocks):
        assert log == pub == b.stamp_ns
        np.testing.assert_array_equal(rows_of(m), b.rows)
    assert [stamp(m) for _, _, m in got[IMPACTS]] == [i.stamp_ns for i in impacts]
    info = json.loads(got[INFO][0][2].data)
    assert info["sample_rate_hz"] == rate
    # sample continuity inside the bag: each block starts where the previous ended
    stamps = np.array([stamp(m) for _, _, m in got[ACCEL]], dtype=np.int64)
    widths = np.array([m.width for _, _, m in got[ACCEL]])
    step = np.round(widths[:-1] * 1e9 / rate).astype(np.int64)
    assert np.all(np.abs(np.diff(stamps) - step) <= 1)
    assert widths.sum() == round(duration * rate)
    # and through rosbags, an independent implementation
    store = get_typestore(Stores.ROS2_JAZZY)
    seen = {}
    with Reader(out) as reader:
        assert reader.message_count == sum(len(v) for v in got.values())
        for conn, ts, raw in reader.messages():
            msg = store.deserialize_cdr(raw, conn.msgtype)
            seen.setdefault(conn.topic, []).append((ts, msg))
    for (ts, msg), b in zip(seen[ACCEL], blocks):
        assert ts == b.stamp_ns
        rows = np.frombuffer(msg.data.tobytes(), dtype=b.rows.dtype)
        np.testing.assert_array_equal(rows, b.rows)
    assert len(seen[IMPACTS]) == len(impacts)
    assert json.loads(seen[INFO][0][1].data)["segment"] == 1


def test_rosbag2_conventions(tmp_path):
    out = tmp_path / "conv"
    generate(out, scenario(daq_rate=12e3), 0.2)
    meta = yaml.safe_load((out / "metadata.yaml").read_text())
    info = meta["rosbag2_bagfile_information"]
    assert info["version"] == 9 and info["storage_identifier"] == "mcap"
    assert info["relative_file_paths"] == ["conv_0.mcap"]
    assert info["files"][0]["message_count"] == info["message_count"]
    assert {"ros_distro", "custom_data", "duration", "starting_time"} <= set(info)
    t = {x["topic_metadata"]["name"]: x for x in info["topics_with_message_count"]}
    accel = t[ACCEL]["topic_metadata"]
    assert accel["type"] == "sensor_msgs/msg/PointCloud2" and accel["serialization_format"] == "cdr"
    assert accel["offered_qos_profiles"][0]["reliability"] == "reliable"
    assert t[INFO]["topic_metadata"]["offered_qos_profiles"][0]["durability"] == "transient_local"
    with open(out / "conv_0.mcap", "rb") as fh:
        r = make_reader(fh)
        summary = r.get_summary()
        schema = next(s for s in summary.schemas.values() if s.name.endswith("PointCloud2"))
        text = schema.data.decode()
        assert text.startswith("# This message holds a collection of N-dimensional points")
        assert "\n" + "=" * 80 + "\nMSG: sensor_msgs/PointField\n" in text
        assert "\nMSG: std_msgs/Header\n" in text and "\nMSG: builtin_interfaces/Time\n" in text
        for ch in summary.channels.values():
            qos = yaml.safe_load(ch.metadata["offered_qos_profiles"])
            assert qos[0]["history"] == "keep_last"
        recs = {rec.name: rec for rec in r.iter_metadata()}
        # rosbag2's record at the end; ours at the start (custom data of a file cut short)
        assert set(recs) == {"rosbag2", "bearing_sim_ros"}
        assert recs["bearing_sim_ros"].metadata["scenario"] == "default"
        inner = yaml.safe_load(recs["rosbag2"].metadata["serialized_metadata"])
        assert inner["storage_identifier"] == "mcap"
        assert summary.chunk_indexes and summary.chunk_indexes[0].compression == "zstd"


def test_never_overwrites(tmp_path):
    out = tmp_path / "exists"
    out.mkdir()
    (out / "keep.txt").write_text("mine")
    with pytest.raises(BagError, match="never overwritten"):
        generate(out, scenario(), 0.01)
    assert (out / "keep.txt").read_text() == "mine"


def test_unwritable_path(tmp_path):
    blocker = tmp_path / "a_file"
    blocker.write_text("x")
    with pytest.raises(BagError, match="cannot create bag directory"):
        BagWriter(blocker / "bag")


@pytest.mark.parametrize("kw,match", [
    ({"compression": "gzip"}, "compression 'gzip'"),
    ({"chunk_size": 10}, "chunk size"),
    ({"split_size": 1000}, "split size"),
    ({"split_duration": -1.0}, ">= 0"),
    ({"compression_level": 23}, r"compression level 23 is outside -5\.\.22 for zstd"),
    ({"compression": "lz4", "compression_level": -1}, r"level -1 is outside 0\.\.16 for lz4"),
])
def test_bad_options(kw, match):
    with pytest.raises(BagError, match=match):
        BagOptions(**kw)


def test_full_disk_is_a_clear_error_and_keeps_the_data(tmp_path, monkeypatch, full_disk):
    full_disk(bag_module, 3_000_000)
    out = tmp_path / "full"
    with pytest.raises(BagError, match="disk is full.*bag reindex"):
        generate(out, scenario(daq_rate=2e6), 2.0,
                 options=BagOptions(chunk_size=256 * 1024))
    monkeypatch.undo()
    meta = reindex(out, log=lambda *_: None)["rosbag2_bagfile_information"]
    assert meta["message_count"] > 10  # what fitted on the disk is readable
    assert meta["custom_data"]["scenario"] == "default"  # kept from the files' own record


def test_kill_9_then_reindex(tmp_path):
    out = tmp_path / "killed"
    proc = subprocess.Popen([sys.executable, "-m", "bearing_sim_ros.cli", "record",
                             "--duration", "60", "--out", str(out), "--set", "daq_rate=2000000",
                             "--chunk-size", "512"], cwd=ROOT, stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE)
    deadline = time.monotonic() + 60
    mcap_file = out / "killed_0.mcap"
    while time.monotonic() < deadline and (not mcap_file.exists()
                                           or mcap_file.stat().st_size < 8_000_000):
        time.sleep(0.1)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert not (out / "metadata.yaml").exists()
    meta = reindex(out, log=lambda *_: None)["rosbag2_bagfile_information"]
    assert (out / "killed_0.mcap.truncated").exists()
    got, _ = read_mcap(out)
    stamps = np.array([stamp(m) for _, _, m in got[ACCEL]], dtype=np.int64)
    widths = np.array([m.width for _, _, m in got[ACCEL]])
    assert len(stamps) > 10 and meta["message_count"] == sum(len(v) for v in got.values())
    assert np.all(np.diff(stamps) == np.round(widths[:-1] * 1e9 / 2e6).astype(np.int64))


def test_topic_type_conflict(tmp_path):
    w = BagWriter(tmp_path / "t")
    w.add_topic(TopicInfo("/x", "std_msgs/msg/String"))
    with pytest.raises(BagError, match="already has type"):
        w.add_topic(TopicInfo("/x", "sensor_msgs/msg/PointCloud2"))
    w.close()


def test_type_hashes_and_stream_info_in_every_split_file(tmp_path):
    # rosbag2 to the letter: RIHS01 type hashes from the ament index (the channel metadata
    # and metadata.yaml), and the latched stream_info at the start of every split file, so a
    # file opened alone has the sample rate
    from bearing_sim_ros.bag.msgdefs import type_hash

    out = tmp_path / "split"
    generate(out, scenario(daq_rate=51200.0), 1.0,
             options=BagOptions(split_duration=0.3, chunk_size=64 * 1024))
    meta = yaml.safe_load((out / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    h = type_hash("sensor_msgs/msg/PointCloud2")
    assert h.startswith("RIHS01_") and len(h) == 7 + 64
    for t in meta["topics_with_message_count"]:
        assert t["topic_metadata"]["type_description_hash"] == type_hash(
            t["topic_metadata"]["type"])
    assert len(meta["relative_file_paths"]) >= 3
    for name in meta["relative_file_paths"]:
        with open(out / name, "rb") as fh:
            r = make_reader(fh)
            assert {c.metadata["topic_type_hash"] for c in r.get_summary().channels.values()} \
                == {h, type_hash("std_msgs/msg/String")}
            infos = [m for _, c, m in r.iter_messages(topics=[INFO])]
        assert len(infos) == 1 and json.loads(cdr.decode_string(infos[0].data))[
            "sample_rate_hz"] == 51200.0


def test_pipelined_generation_writes_the_same_bag(tmp_path):
    """The stream's thread (issue "Speed where users wait") changes nothing: the MCAP file
    is the same byte for byte as the one written one chunk after the other, with the preview
    topics and impacts on."""
    sc = scenario(daq_rate=51200.0)
    sc = Scenario(sc.model, sc.daq, NodeSettings(preview_rate=50.0))
    files = []
    for pipeline in (True, False):
        out = tmp_path / f"p{int(pipeline)}" / "bag"  # the name is inside the file
        generate(out, sc, 0.3, pipeline=pipeline)
        files.append(sorted(out.glob("*.mcap")))
    assert len(files[0]) == len(files[1]) == 1
    assert files[0][0].read_bytes() == files[1][0].read_bytes()


def test_an_error_in_the_stream_thread_reaches_the_caller_and_keeps_the_bag(tmp_path,
                                                                           monkeypatch):
    from bearing_sim_ros.physics.simulator import Simulator

    calls = {"n": 0}
    real = Simulator.step

    def failing(self, n):  # in the stream's thread
        calls["n"] += 1
        if calls["n"] == 20:
            raise RuntimeError("stream failed")
        return real(self, n)

    monkeypatch.setattr(Simulator, "step", failing)
    out = tmp_path / "broken"
    with pytest.raises(RuntimeError, match="stream failed"):
        generate(out, scenario(daq_rate=12e3), 2.0)
    monkeypatch.undo()
    meta = reindex(out, log=lambda *_: None)["rosbag2_bagfile_information"]
    assert meta["message_count"] >= 19  # the chunks before the failure are in the bag


def test_failed_background_fsync_is_a_write_error(tmp_path, monkeypatch):
    """fsync runs in its own thread (bag/writer.py _Syncer); when it fails, the next write
    raises the writer's error naming the bag and the repair, and the bag keeps what was
    flushed before; an fsync failing after the last write is raised by close."""
    import threading

    calls = []
    real = bag_module.os.fsync
    armed = {"on": False}

    def failing_fsync(fd):
        # the background thread's fsync fails once armed; the head's, synced in the writing
        # thread when a file opens or a topic is added (issue 29), and the first message's
        # flush succeed
        if threading.current_thread().name != "bag-fsync" or not armed["on"]:
            return real(fd)
        calls.append(fd)
        raise OSError(5, "Input/output error")

    def first_message(w):
        w.write("/t", cdr.encode_string("x"), 0, 0)  # on disk at once (issue 29)
        w._syncer.wait()
        armed["on"] = True

    monkeypatch.setattr(bag_module.os, "fsync", failing_fsync)
    info = TopicInfo("/t", "std_msgs/msg/String")
    w = BagWriter(tmp_path / "b", BagOptions(flush_interval=0.1))
    w.add_topic(info)
    first_message(w)
    for t in (30_000_000, 70_000_000):  # the second of them flushes (70 + 40 >= 100 ms)
        w.write("/t", cdr.encode_string("x"), t, 0)
    w._syncer.wait()
    assert calls
    with pytest.raises(BagError, match="Input/output error.*bag reindex"):
        w.write("/t", cdr.encode_string("y"), 200_000_000, 0)
    w.close()
    assert reindex(tmp_path / "b", log=lambda *_: None)["rosbag2_bagfile_information"][
        "message_count"] >= 3

    armed["on"] = False
    w = BagWriter(tmp_path / "c", BagOptions(flush_interval=0.1))
    w.add_topic(info)
    first_message(w)
    for t in (20_000_000, 100_000_000):  # the last write flushes; its fsync fails later
        w.write("/t", cdr.encode_string("x"), t, 0)
    with pytest.raises(BagError, match="Input/output error"):
        w.close()
