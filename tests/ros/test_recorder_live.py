"""The live path: bearing_sim node and bearing_sim_recorder in separate processes."""

import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from bearing_sim_ros.config.scenario import Scenario
from bearing_sim_ros.config.settings import NodeSettings
from bearing_sim_ros.daq.parameters import DaqParameters
from bearing_sim_ros.offline.record import ACCEL, IMPACTS, INFO, generate
from bearing_sim_ros.physics.parameters import ModelParameters

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "bag"))
from test_bag import read_mcap, rows_of, stamp  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]


def start(module, *args):
    return subprocess.Popen([sys.executable, "-m", module, "--ros-args", *args], cwd=ROOT,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def stop(proc, sig=signal.SIGINT):
    proc.send_signal(sig)
    out, err = proc.communicate(timeout=30)
    return proc.returncode, err


def wait_for_file(path, timeout=60.0, min_bytes=100_000):
    """Until the recorder has written some data (the file exists before the node is up)."""
    end = time.monotonic() + timeout
    while time.monotonic() < end and not (path.exists() and path.stat().st_size >= min_bytes):
        time.sleep(0.1)


def record_live(out, node_args, seconds):
    """Node and recorder in two processes; record ``seconds`` once data flows; stop both."""
    node = start("bearing_sim_ros.ros.node", *node_args)
    rec = start("bearing_sim_ros.ros.recorder_node", "-p", f"out:={out}")
    try:
        wait_for_file(out / f"{out.name}_0.mcap")
        time.sleep(seconds)
    finally:
        rcode, rerr = stop(rec)
        ncode, nerr = stop(node, signal.SIGTERM)
    assert rcode == 0, rerr
    assert ncode == 0, nerr


def test_live_recording_at_2mhz_is_continuous(tmp_path):
    out = tmp_path / "live"
    record_live(out, ["-p", "daq_rate:=2000000.0"], 5.0)
    got, meta = read_mcap(out)
    blocks = got[ACCEL]
    stamps = np.array([stamp(m) for _, _, m in blocks], dtype=np.int64)
    widths = np.array([m.width for _, _, m in blocks])
    # complete and continuous from the first recorded block to the last
    assert np.all(np.abs(np.diff(stamps) - np.round(widths[:-1] * 1e9 / 2e6)) <= 1)
    assert widths.sum() > 1.0 * 2e6  # at least a second of the 5 s (a loaded machine lags)
    assert meta["topics_with_message_count"][0]["message_count"] == len(blocks)
    # log time is the receive time, publish time the sender's, which comes first
    assert all(log >= pub for log, pub, _ in blocks)
    assert len(got[IMPACTS]) > 64 and INFO in got and "/diagnostics" in got
    # rosbag2 to the letter: the publisher's type hash, its QoS as offered (DDS does not
    # carry the history: 'unknown', depth 0, as `ros2 bag record` writes it)
    from bearing_sim_ros.bag.msgdefs import type_hash

    for t in meta["topics_with_message_count"]:
        tm = t["topic_metadata"]
        assert tm["type_description_hash"] == type_hash(tm["type"]) != ""
        assert tm["offered_qos_profiles"][0]["history"] == "unknown"


def test_live_and_offline_paths_give_identical_payloads(tmp_path):
    out = tmp_path / "fast"
    record_live(out, ["-p", "time_mode:=fast", "-p", "daq_rate:=12000.0", "-p",
                      "radial_load:=500.0"], 3.0)
    live, _ = read_mcap(out)
    last = max(stamp(m) for _, _, m in live[ACCEL]) * 1e-9
    offline = tmp_path / "offline"
    generate(offline, Scenario(ModelParameters().with_updates({"radial_load": 500.0}),
                               DaqParameters(daq_rate=12000.0), NodeSettings()), last + 0.1)
    off, _ = read_mcap(offline)
    by_stamp = {stamp(m): m for _, _, m in off[ACCEL]}
    assert len(live[ACCEL]) > 20
    for _, _, m in live[ACCEL]:
        ref = by_stamp[stamp(m)]
        assert (m.width, m.point_step, m.header.frame_id) == (ref.width, ref.point_step,
                                                              ref.header.frame_id)
        assert [(f.name, f.offset, f.datatype) for f in m.fields] == \
            [(f.name, f.offset, f.datatype) for f in ref.fields]
        np.testing.assert_array_equal(rows_of(m), rows_of(ref))
    imp = {stamp(m): bytes(m.data) for _, _, m in off[IMPACTS]}
    for _, _, m in live[IMPACTS]:
        assert bytes(m.data) == imp[stamp(m)]


def test_kill_9_of_the_live_recorder_then_reindex(tmp_path):
    from bearing_sim_ros.bag.reindex import reindex

    out = tmp_path / "crash"
    node = start("bearing_sim_ros.ros.node", "-p", "daq_rate:=2000000.0")
    rec = start("bearing_sim_ros.ros.recorder_node", "-p", f"out:={out}", "-p",
                "chunk_size_kib:=1024")
    try:
        wait_for_file(out / "crash_0.mcap")
        end = time.monotonic() + 30
        while time.monotonic() < end and (out / "crash_0.mcap").stat().st_size < 10_000_000:
            time.sleep(0.1)
        rec.kill()
        rec.communicate(timeout=30)
    finally:
        stop(node, signal.SIGTERM)
    assert not (out / "metadata.yaml").exists()
    reindex(out, log=lambda *_: None)
    got, meta = read_mcap(out)
    stamps = np.array([stamp(m) for _, _, m in got[ACCEL]], dtype=np.int64)
    widths = np.array([m.width for _, _, m in got[ACCEL]])
    assert len(stamps) > 10
    assert np.all(np.abs(np.diff(stamps) - np.round(widths[:-1] * 1e9 / 2e6)) <= 1)
