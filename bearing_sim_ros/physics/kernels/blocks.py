"""Filling a table's rows in parallel threads: the compiled builders release the GIL and
each block of rows is a pure function of its row range, so the table is the same for any
number of threads (the phase table's Newton runs restart at every TABLE_BLOCK rows, wherever
the ranges are cut).

Fork-safe: a child forked while a table was being filled (the parent's runner threads do
not exist in it, their lock may be held) gets runners of its own on first use, and every
table not complete at the fork has its unfinished blocks filled again there (a block is a
pure function of its rows: the same contents)."""

from __future__ import annotations

import os
import threading
import weakref
from typing import Callable

_lock = threading.Lock()


def fill_rows(fill: Callable[..., None], n_rows: int, block: int, *args) -> None:
    """``fill(*args, j0, j1)`` over rows 0 .. n_rows - 1, in as many contiguous ranges (whole
    blocks of ``block`` rows) as there are cores, in parallel when there are several (a
    BlockFill the caller waits for whole: ahead of any background table)."""
    workers = os.cpu_count() or 1
    n_blocks = -(-n_rows // block)
    parts = min(workers, n_blocks)
    if parts <= 1:
        fill(*args, 0, n_rows)
        return
    per = -(-n_blocks // parts) * block
    ranges = BlockFill()
    for a in range(0, n_rows, per):
        ranges.submit(a, fill, *args, a, min(a + per, n_rows))
    ranges.start()
    ranges.wait_all()


def _run(fn: Callable[..., None], args: tuple) -> None:
    """One block (the test of the background fill wraps it to delay every block)."""
    fn(*args)


class _Runners:
    """Threads (one per core) that fill the blocks of every table being filled: the newest
    table's first, each table's in the order they were submitted. One condition guards
    the queue and the blocks done; a caller waiting for blocks waits on it too."""

    def __init__(self) -> None:
        self.cv = threading.Condition()
        self.fills: list[BlockFill] = []  # with blocks not started yet; the newest last
        for i in range(os.cpu_count() or 1):
            threading.Thread(target=self._loop, name=f"bearing-sim-fill-{i}",
                             daemon=True).start()

    def add(self, fill: "BlockFill") -> None:
        """Queue ``fill`` (again: it moves to the front)."""
        with self.cv:
            if fill in self.fills:
                self.fills.remove(fill)
            if fill._next < len(fill._jobs):
                self.fills.append(fill)
                self.cv.notify_all()

    def _take(self):
        while self.fills:
            fill = self.fills[-1]
            while fill._next < len(fill._jobs):
                fill._next += 1
                job = fill._jobs[fill._next - 1]
                if job[0] not in fill._done:  # done before a fork: not again
                    return fill, job
            self.fills.pop()
        return None

    def _loop(self) -> None:
        while True:
            with self.cv:
                while (job := self._take()) is None:
                    self.cv.wait()
            fill, (key, fn, args) = job
            try:
                _run(fn, args)
                error = None
            except BaseException as e:  # noqa: BLE001 - raised to the waiter
                error = e
            with self.cv:
                fill._done[key] = error
                self.cv.notify_all()


_runners: _Runners | None = None
#: the fills handed to the runners and not known complete (what a forked child's new
#: runners take up)
_started: "weakref.WeakSet[BlockFill]" = weakref.WeakSet()


def _runners_started() -> _Runners:
    global _runners
    with _lock:
        if _runners is None:
            _runners = _Runners()
            for fill in list(_started):  # after a fork: the tables the parent was filling
                _runners.add(fill)
        return _runners


def _after_fork_in_child() -> None:
    """The parent's runners are gone: new ones on first use, and the unfinished blocks of
    every table not complete (those that were running included) queued for them."""
    global _runners, _lock
    _runners, _lock = None, threading.Lock()
    for fill in list(_started):
        fill._next = 0  # the runners skip the blocks done


os.register_at_fork(after_in_child=_after_fork_in_child)


class BlockFill:
    """A table's blocks, filled by the runner threads in the order they are submitted (the
    newest table's before an older one's); a caller waits for the blocks it needs
    (Simulator: the cage phases of its next steps), so the table is used while the rest of
    it is being filled. The contents do not depend on the order: every block is a pure
    function of its rows (and of blocks it waits for, submitted before it: those have been
    started already). Submitting a block is a list entry; the runners take them from
    :meth:`start` on (a pool's futures for all the blocks held the GIL for a millisecond
    before the first could start)."""

    def __init__(self) -> None:
        self._jobs: list[tuple] = []
        self._next = 0         # the next block to start (guarded by the runners' condition)
        self._done: dict = {}  # key -> None, or the exception its block raised
        self._complete = False

    def submit(self, key, fill: Callable[..., None], *args) -> None:
        self._jobs.append((key, fill, args))

    def start(self) -> None:
        """Hand the blocks to the runners (again, when the simulator returns to this table:
        its blocks not started yet go first)."""
        if not self._complete:
            _started.add(self)
            _runners_started().add(self)

    @property
    def complete(self) -> bool:
        """Every block filled (a failure in one is raised here)."""
        if not self._complete and len(self._done) == len(self._jobs):
            self.wait_all()
        return self._complete

    def wait(self, keys) -> None:
        """Until the blocks ``keys`` are filled (a failure in one is raised here)."""
        if self._complete:
            return
        done = self._done
        cv = _runners_started().cv
        with cv:
            for k in keys:
                while k not in done:
                    cv.wait()
        for k in keys:
            if done[k] is not None:
                raise done[k]

    def wait_all(self) -> None:
        if not self._complete:
            self.wait([key for key, _, _ in self._jobs])
            self._complete = True
            _started.discard(self)


__all__ = ["BlockFill", "fill_rows"]
