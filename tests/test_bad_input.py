"""Every command against a table of bad inputs: exit status 2, a message that names the
culprit, no traceback, and nothing written or lost. Then the faults: a full disk, a
failed repair, an interrupted write (atomic files)."""

import errno
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from bearing_sim_ros.cli import main

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def good_bag(tmp_path_factory):
    """A small recorded bag (12 kHz, 2.5 s: three chunks of 1 s or less) to damage in copies."""
    bag = tmp_path_factory.mktemp("good") / "bag"
    assert main(["record", "--duration", "2.5", "--set", "daq_rate=12000", "--out",
                 str(bag)]) == 0
    return bag


def run_cli(capsys, argv):
    code = main(argv)
    err = capsys.readouterr().err
    assert "Traceback" not in err
    return code, err


#: (argv with {tmp} for a fresh directory, message, paths under {tmp} that must not appear)
BAD = [
    # settings that `record` never checked (the node did): one validator for both
    (["record", "--duration", "0.05", "--set", "max_block_samples=-5", "--out", "{tmp}/y"],
     "max_block_samples", ["y"]),
    (["record", "--duration", "0.05", "--set", "max_block_samples=0", "--out", "{tmp}/y"],
     "max_block_samples", ["y"]),
    (["record", "--duration", "0.05", "--set", "chunk_period=abc", "--out", "{tmp}/y"],
     "chunk_period", ["y"]),
    (["record", "--duration", "0.05", "--set", "chunk_period=.nan", "--out", "{tmp}/y"],
     "chunk_period", ["y"]),
    (["record", "--duration", "0.05", "--set", "chunk_period=0", "--out", "{tmp}/y"],
     "chunk_period", ["y"]),
    (["record", "--duration", "0.05", "--set", "time_mode=warp", "--out", "{tmp}/y"],
     "time_mode", ["y"]),
    (["record", "--duration", "0.05", "--set", "reliable=maybe", "--out", "{tmp}/y"],
     "reliable", ["y"]),
    (["record", "--duration", "0.05", "--set", "qos_depth=-1", "--out", "{tmp}/y"],
     "qos_depth", ["y"]),
    # arguments that raised tracebacks
    (["simulate", "--duration", "1e-9", "--out", "{tmp}/a.npz"], "shorter than one time step",
     ["a.npz"]),
    (["simulate", "--duration", "nan", "--out", "{tmp}/a.npz"], "--duration", ["a.npz"]),
    (["record", "--duration", "0.05", "--chunk-size", "nan", "--out", "{tmp}/c"], "--chunk-size",
     ["c"]),
    (["record", "--duration", "0.05", "--split-size", "nan", "--out", "{tmp}/c"], "--split-size",
     ["c"]),
    (["record", "--duration", "0.05", "--split-duration", "nan", "--out", "{tmp}/c"],
     "--split-duration", ["c"]),
    (["record", "--duration", "-1", "--out", "{tmp}/c"], "--duration", ["c"]),
    (["record", "--duration", "0.05", "--compression-level", "23", "--out", "{tmp}/c"],
     "compression level 23 is outside -5..22 for zstd", ["c"]),
    (["record", "--duration", "0.05", "--compression", "lz4", "--compression-level", "-1",
      "--out", "{tmp}/c"], "compression level -1 is outside 0..16 for lz4", ["c"]),
    (["run", "--duration", "-1", "--out", "{tmp}/r"], "--duration", ["r"]),
    (["simulate", "--duration", "0.01", "--params", "{tmp}/binary.yaml", "--out",
      "{tmp}/a.npz"], "not text", ["a.npz"]),
    (["simulate", "--duration", "0.01", "--params", "{tmp}/list.yaml", "--out", "{tmp}/a.npz"],
     "not name: value pairs", ["a.npz"]),
    (["simulate", "--duration", "0.01", "--params", "{tmp}/keys.yaml", "--out", "{tmp}/a.npz"],
     "is not a string", ["a.npz"]),
    # paths
    (["record", "--duration", "0.05", "--set", "scenario=../../x"], "scenario", []),
    (["record", "--duration", "0.05", "--set", "scenario=/abs"], "scenario", []),
    (["simulate", "--duration", "0.01", "--out", "{tmp}/adir"], "is a directory", []),
    (["simulate", "--duration", "0.01", "--out", "{tmp}/missing/a.npz"], "does not exist",
     ["missing"]),
    (["plot", "{tmp}/nothing", "--out", "{tmp}/missing/p.png"], "does not exist", ["missing"]),
    (["plot", "{tmp}/nothing", "--out", "{tmp}/afile/p.png"], "does not exist", []),
    (["plot", "{tmp}/nothing", "--out", "{tmp}/existing.png"], "exists", []),
    (["figures", "--out", "{tmp}/missing/deeper"], "does not exist", ["missing"]),
    (["figures", "--out", "{tmp}/afile"], "not a directory", []),
    # inputs that meant nothing
    (["analyze", "{tmp}/nothing"], "not a bag directory", []),
    (["analyze", "{tmp}/adir", "--window", "nan"], "--window", []),
    (["analyze", "{tmp}/adir", "--band", "5000", "100"], "--band", []),
    (["analyze", "{tmp}/adir", "--band", "0", "100"], "--band", []),
    (["analyze", "{tmp}/adir", "--monitor", "{tmp}/missing.yaml"], "--monitor", []),
    (["record", "--duration", "0.05", "--set", "monitor_params={tmp}/missing.yaml",
      "--out", "{tmp}/c"], "monitor_params", ["c"]),
    (["bag", "reindex", "{tmp}/afile"], "not a bag directory", []),
    (["bag", "reindex", "{tmp}/adir"], "holds no", []),
    (["bag", "reindex", "{tmp}/notmcap"], "not an MCAP file", []),
]


@pytest.mark.parametrize("argv,message,absent", BAD, ids=[" ".join(b[0][:3]) + " " +
                                                         b[1] for b in BAD])
def test_bad_input_is_exit_2_with_a_message(tmp_path, capsys, monkeypatch, argv, message,
                                            absent):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "binary.yaml").write_bytes(b"\x89PNG\x00\xff\xfe binary")
    (tmp_path / "list.yaml").write_text("bearing_sim:\n  ros__parameters: [1, 2]\n")
    (tmp_path / "keys.yaml").write_text("bearing_sim:\n  ros__parameters:\n    1: 2\n")
    (tmp_path / "adir").mkdir()
    (tmp_path / "afile").write_text("a file")
    (tmp_path / "existing.png").write_bytes(b"keep")
    (tmp_path / "notmcap").mkdir()
    (tmp_path / "notmcap" / "notmcap_0.mcap").write_text("this is not MCAP")
    before = sorted(p.name for p in tmp_path.rglob("*"))
    code, err = run_cli(capsys, [a.replace("{tmp}", str(tmp_path)) for a in argv])
    assert code == 2, err
    assert message in err
    for name in absent:
        assert not (tmp_path / name).exists()
    assert sorted(p.name for p in tmp_path.rglob("*")) == before  # nothing written
    assert (tmp_path / "existing.png").read_bytes() == b"keep"
    assert not (tmp_path / "bags").exists() and not (tmp_path.parent / "x").exists()


def test_a_tiny_speed_is_valid_and_finite(tmp_path, capsys):
    out = tmp_path / "s.npz"
    code, err = run_cli(capsys, ["simulate", "--duration", "0.01", "--set", "speed_rpm=1e-300",
                                 "--out", str(out)])
    assert code == 0, err
    with np.load(out) as z:
        assert np.isfinite(z["housing_accel"]).all()


def _damaged(good_bag, tmp_path, how):
    bag = tmp_path / "bag"
    shutil.copytree(good_bag, bag)
    mcap = bag / "bag_0.mcap"
    if how == "truncated":
        data = mcap.read_bytes()
        mcap.write_bytes(data[: len(data) // 2])
    elif how == "metadata":
        (bag / "metadata.yaml").write_text("rosbag2_bagfile_information: [oops")
    elif how == "missing file":
        mcap.unlink()
    return bag


@pytest.mark.parametrize("how,message", [("truncated", "bag reindex"),
                                         ("metadata", "damaged"),
                                         ("missing file", "missing")])
@pytest.mark.parametrize("command", ["analyze", "plot"])
def test_damaged_bags_say_what_is_wrong(good_bag, tmp_path, capsys, how, message, command):
    bag = _damaged(good_bag, tmp_path, how)
    argv = [command, str(bag)] + (["--out", str(tmp_path / "p.png")] if command == "plot" else [])
    code, err = run_cli(capsys, argv)
    assert code == 2 and message in err
    assert not (tmp_path / "p.png").exists()


def test_truncated_bag_reads_again_after_reindex(good_bag, tmp_path, capsys):
    bag = _damaged(good_bag, tmp_path, "truncated")
    assert run_cli(capsys, ["bag", "reindex", str(bag)])[0] == 0
    assert run_cli(capsys, ["analyze", str(bag)])[0] == 0


def test_an_empty_bag_is_refused(tmp_path, capsys):
    from bearing_sim_ros.bag import cdr
    from bearing_sim_ros.bag.writer import BagWriter
    from bearing_sim_ros.daq.parameters import DaqParameters
    from bearing_sim_ros.offline.record import INFO, topics
    from bearing_sim_ros.physics.parameters import ModelParameters
    from bearing_sim_ros.stream.sample_stream import SampleStream

    bag = tmp_path / "empty"
    with BagWriter(bag) as w:
        for t in topics(10):
            w.add_topic(t)
        info = SampleStream(ModelParameters(), DaqParameters()).info("f", {
            "scenario": "default", "time_mode": "fast"})
        w.write(INFO, cdr.encode_string(info), 0, 0)
    code, err = run_cli(capsys, ["analyze", str(bag)])
    assert code == 2 and "no samples" in err


def test_band_above_nyquist_is_refused(good_bag, capsys):
    code, err = run_cli(capsys, ["analyze", str(good_bag), "--band", "1000", "7000"])
    assert code == 2 and "Nyquist" in err


def test_default_bag_names_never_collide(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    for _ in range(2):
        assert run_cli(capsys, ["record", "--duration", "0.02"])[0] == 0
    names = sorted(p.name for p in (tmp_path / "bags").iterdir())
    # two bags: in the same second the second one gets "_2", else its own timestamp
    assert len(names) == 2
    assert names[1] == names[0] + "_2" or (
        names[0] != names[1] and not names[1].endswith("_2")), names


def test_plot_force_overwrites(tmp_path, capsys):
    npz, png = tmp_path / "s.npz", tmp_path / "p.png"
    assert main(["simulate", "--duration", "0.02", "--out", str(npz)]) == 0
    png.write_bytes(b"old")
    assert run_cli(capsys, ["plot", str(npz), "--out", str(png), "--force"])[0] == 0
    assert png.stat().st_size > 10_000


# -- faults -------------------------------------------------------------------------------

def _enospc(*_args, **_kwargs):
    raise OSError(errno.ENOSPC, "No space left on device")


def test_simulate_force_keeps_the_good_file_when_the_write_fails(tmp_path, capsys,
                                                                  monkeypatch):
    out = tmp_path / "s.npz"
    assert main(["simulate", "--duration", "0.01", "--out", str(out)]) == 0
    good = out.read_bytes()
    monkeypatch.setattr(np, "savez", _enospc)
    code, err = run_cli(capsys, ["simulate", "--duration", "0.02", "--out", str(out),
                                 "--force"])
    assert code == 1 and "disk is full" in err and "unchanged" in err
    assert out.read_bytes() == good
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.npz"]  # no partial file


def test_record_on_a_full_disk_is_exit_1_and_keeps_every_completed_chunk(
        tmp_path, capsys, monkeypatch, full_disk):
    from bearing_sim_ros.bag import writer as bag_module
    from bearing_sim_ros.offline.readback import read_stream

    full_disk(bag_module, 40_000_000)  # about 2.3 s of the 2 MHz stream (17 MB/s with zstd)
    bag = tmp_path / "full"
    code, err = run_cli(capsys, ["record", "--duration", "10", "--set", "daq_rate=2000000",
                                 "--out", str(bag)])
    assert code == 1 and "disk is full" in err and "Every chunk completed" in err
    monkeypatch.undo()
    assert run_cli(capsys, ["bag", "reindex", str(bag)])[0] == 0
    s = read_stream(bag, max_samples=0)
    # chunks are written every second of stream: what fitted is kept whole, in order
    assert s.span > 1.5 and s.gaps == 0


def test_reindex_on_a_full_disk_leaves_nothing_behind(good_bag, tmp_path, capsys,
                                                      monkeypatch):
    from bearing_sim_ros.bag import reindex as reindex_module

    bag = _damaged(good_bag, tmp_path, "truncated")
    before = {p.name: p.read_bytes() for p in bag.iterdir()}
    real_open = open

    def failing_open(p, mode="r", *a, **k):
        if "w" in mode:
            raise OSError(errno.ENOSPC, "No space left on device")
        return real_open(p, mode, *a, **k)

    monkeypatch.setattr(reindex_module, "open", failing_open, raising=False)
    code, err = run_cli(capsys, ["bag", "reindex", str(bag)])
    assert code == 1 and "unchanged" in err
    assert {p.name: p.read_bytes() for p in bag.iterdir()} == before


def test_writer_flushes_a_chunk_every_second_of_stream(tmp_path):
    # loss bounded in time, not in bytes: whatever the rate, no chunk spans more than the
    # flush interval (1 s) plus one block, so a kill -9 loses at most about one second
    from mcap.reader import make_reader

    for rate in ("640", "51200"):
        bag = tmp_path / f"b{rate}"
        assert main(["record", "--duration", "3.5", "--set", f"daq_rate={rate}", "--out",
                     str(bag)]) == 0
        with open(bag / f"{bag.name}_0.mcap", "rb") as fh:
            chunks = make_reader(fh).get_summary().chunk_indexes
        spans = [(c.message_end_time - c.message_start_time) * 1e-9 for c in chunks]
        # (impacts are stamped at contact, up to the DAQ look-ahead, 32 samples, ahead)
        assert len(chunks) >= 3 and max(spans) <= 1.0 + 32 / float(rate) + 0.021


def test_kill_9_of_the_offline_recorder_loses_at_most_a_second(tmp_path):
    # the generator runs in a child that prints the simulated time it reached; after kill -9
    # and reindex, the bag holds the stream up to at most ~1 s before that time
    code = ("import sys\n"
            "from bearing_sim_ros.config import load_scenario\n"
            "from bearing_sim_ros.offline.record import generate\n"
            "generate(__import__('pathlib').Path(sys.argv[1]), load_scenario([], "
            "['daq_rate=51200']), 600.0, progress=lambda f: print(f * 600.0, flush=True))\n")
    bag = tmp_path / "killed"
    proc = subprocess.Popen([sys.executable, "-c", code, str(bag)], cwd=ROOT,
                            stdout=subprocess.PIPE, text=True)
    reached = 0.0
    while reached < 4.0:
        reached = float(proc.stdout.readline())
    os.kill(proc.pid, 9)
    proc.wait()
    from bearing_sim_ros.bag.reindex import reindex
    from bearing_sim_ros.offline.readback import read_stream

    reindex(bag, log=lambda *_: None)
    s = read_stream(bag, max_samples=0)
    assert s.gaps == 0 and reached - 1.1 < s.span <= reached + 0.1
