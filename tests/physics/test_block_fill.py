"""The runner threads of the background table fill (physics/kernels/blocks.py BlockFill):
one table's blocks in submission order, the newest table's before an older one's, a wait
returns once its blocks are done and raises a block's failure."""

from __future__ import annotations

import os
import threading
import time

import pytest

from bearing_sim_ros.physics.kernels.blocks import BlockFill


def _fill(order: list, n: int, tag: str, gate: threading.Event | None = None) -> BlockFill:
    def block(i):
        if gate is not None:
            gate.wait(5.0)
        order.append((tag, i))
        time.sleep(0.001)

    fill = BlockFill()
    for i in range(n):
        fill.submit((tag, i), block, i)
    return fill


def test_blocks_in_order_and_the_newest_table_first():
    runners = os.cpu_count() or 1
    n_old = 4 * runners + 20
    order: list = []
    gate = threading.Event()
    old = _fill(order, n_old, "old", gate)
    old.start()  # its first blocks wait at the gate, one in every runner
    time.sleep(0.05)
    new = _fill(order, 6, "new")
    new.start()
    gate.set()
    new.wait([("new", 5)])
    old.wait_all()
    assert old.complete and new.complete
    olds = [i for t, i in order if t == "old"]
    assert sorted(olds) == list(range(n_old))
    # taken in order: a block finishes within a few places of its turn
    assert all(abs(olds.index(i) - i) <= 2 * runners for i in range(n_old))
    # the new table's blocks all ran before the old table's not yet started
    assert max(k for k, (t, _) in enumerate(order) if t == "new") < 3 * runners + 6


def test_wait_raises_the_failure_of_a_block():
    def bad():
        raise ValueError("row 7 did not converge")

    fill = BlockFill()
    fill.submit("a", lambda: None)
    fill.submit("b", bad)
    fill.start()
    fill.wait(["a"])
    with pytest.raises(ValueError, match="row 7"):
        fill.wait(["b"])
    with pytest.raises(ValueError, match="row 7"):
        fill.wait_all()


@pytest.mark.skipif(not hasattr(os, "fork"), reason="POSIX fork")
def test_a_child_forked_mid_fill_fills_the_table_itself():
    """A process forked while a table is being filled (blocks running and queued in the
    parent's runner threads, which the child does not have) fills the unfinished blocks
    itself: its wait returns (it used to wait for ever), every block exactly once there."""
    parent = os.getpid()
    order: list = []
    gate = threading.Event()

    def block(i):
        if os.getpid() == parent:
            gate.wait(5.0)
        order.append(i)

    runners = os.cpu_count() or 1
    n = 3 * runners + 5
    fill = BlockFill()
    for i in range(n):
        fill.submit(i, block, i)
    fill.start()
    time.sleep(0.05)  # every runner holds a block at the gate
    pid = os.fork()
    if pid == 0:  # the child: no test framework here, only an exit status
        import signal

        signal.alarm(20)  # a hang ends the child (and fails the test)
        try:
            fill.wait_all()
            ok = fill.complete and sorted(order) == list(range(n))
        except BaseException:  # noqa: BLE001
            ok = False
        os._exit(0 if ok else 1)
    _, status = os.waitpid(pid, 0)
    gate.set()
    fill.wait_all()
    assert sorted(order) == list(range(n))
    assert os.WIFEXITED(status) and os.WEXITSTATUS(status) == 0, status
