"""A handful of the crash-point benchmark's instants on every make test (issue 29, item 2;
benchmarks/crash_points.py runs 25 per rate and path): `record` (offline) and the
recorder beside a node (live) killed with SIGKILL at start-up, just after a split
rollover and during the close, at 51.2 kHz; after `bag reindex` every bag opens in the
project's reader and in rosbags with the same messages, and the loss is <= 1 s."""

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))
import crash_points  # noqa: E402

INSTANTS = [("start-up", 2.0), ("rollover", 0.02), ("close", 0.01)]


@pytest.mark.parametrize("path", ["offline", "live"])
def test_a_kill_at_start_up_rollover_and_close_leaves_a_bag_that_opens(tmp_path, path,
                                                                        monkeypatch):
    monkeypatch.setattr(crash_points, "plan", lambda n: INSTANTS)
    got = crash_points.run([51200.0], len(INSTANTS), [path], tmp_path, show=lambda o: None)
    assert [o.phase for o in got] == [p for p, _ in INSTANTS]
    for o in got:
        assert o.opened, o
        assert o.loss <= 1.0, o
    # the rollover kill landed in a recording (messages kept)
    assert all(o.messages > 0 for o in got if o.phase == "rollover"), got
