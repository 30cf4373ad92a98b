"""Filling a table's rows in parallel threads: the compiled builders release the GIL and
each block of rows is a pure function of its row range, so the table is the same for any
number of threads (the phase table's Newton runs restart at every TABLE_BLOCK rows, wherever
the ranges are cut)."""

from __future__ import annotations

import os
import threading
from concurrent.futures import ThreadPoolExecutor
from typing import Callable

_lock = threading.Lock()
_pool: ThreadPoolExecutor | None = None


def _executor() -> ThreadPoolExecutor:
    global _pool
    with _lock:
        if _pool is None:
            _pool = ThreadPoolExecutor(max_workers=os.cpu_count() or 1,
                                       thread_name_prefix="bearing-sim-table")
        return _pool


def fill_rows(fill: Callable[..., None], n_rows: int, block: int, *args) -> None:
    """``fill(*args, j0, j1)`` over rows 0 .. n_rows - 1, in as many contiguous ranges (whole
    blocks of ``block`` rows) as there are cores, in parallel when there are several."""
    workers = os.cpu_count() or 1
    n_blocks = -(-n_rows // block)
    parts = min(workers, n_blocks)
    if parts <= 1:
        fill(*args, 0, n_rows)
        return
    per = -(-n_blocks // parts) * block
    ranges = [(a, min(a + per, n_rows)) for a in range(0, n_rows, per)]
    for f in [_executor().submit(fill, *args, a, b) for a, b in ranges]:
        f.result()


class BlockFill:
    """A table's blocks filled in the shared pool's threads in the order they are submitted,
    each a future; a caller waits for the blocks it needs (Simulator: the cage phases of its
    next steps), so the table is used while the rest of it is being filled. The contents do
    not depend on the order: every block is a pure function of its rows (and of blocks it
    waits for, submitted before it: the pool starts tasks in submission order)."""

    def __init__(self) -> None:
        self._futures: dict = {}
        self._complete = False

    def submit(self, key, fill: Callable[..., None], *args) -> None:
        self._futures[key] = _executor().submit(fill, *args)

    @property
    def complete(self) -> bool:
        """Every block filled (a failure in one is raised here)."""
        if not self._complete and all(f.done() for f in self._futures.values()):
            self.wait_all()
        return self._complete

    def wait(self, keys) -> None:
        """Until the blocks ``keys`` are filled (a failure in one is raised here)."""
        if self._complete:
            return
        for k in keys:
            self._futures[k].result()

    def wait_all(self) -> None:
        if not self._complete:
            self.wait(list(self._futures))
            self._complete = True


__all__ = ["BlockFill", "fill_rows"]
