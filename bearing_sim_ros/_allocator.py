"""The C allocator's thresholds, set once per process (glibc only; issue 27, item 3).

A chunk of the stream allocates arrays of 0.1-2 MB (the simulator's outputs at 1/dt, the
DAQ's stages). glibc serves an allocation above its mmap threshold (128 kB at first, raised
on the fly up to 32 MB as mapped blocks are freed) with fresh pages from the kernel, and it
returns the free top of its heap to the kernel above its trim threshold (twice the mmap
threshold). Which of the two a chunk meets depends on what the process freed before: the
first simulator of a process ran on recycled memory, a second one on fresh pages, 20-30
thousand page faults per second of signal, 2-3x slower (measured: benchmarks/bench_physics.py
--in-a-row, docs/benchmarks.md). Setting both thresholds fixes the choice: blocks up to
MMAP_THRESHOLD come from the heap, and up to TRIM_THRESHOLD of freed heap is kept for the
next chunk, so every simulator of a process runs on recycled pages.

It overrides glibc's own ``MALLOC_TRIM_THRESHOLD_`` and ``MALLOC_MMAP_THRESHOLD_``: Dask's
nanny sets the trim threshold to 64 kB in every worker's environment (its
``distributed.nanny.pre-spawn-environ``), and a dataset's workers then stepped on fresh
pages in every chunk. ``BEARING_SIM_MALLOC=default`` leaves the allocator as glibc and the
environment set it. Other C libraries (musl, macOS) are left alone. Set when the package is
imported (``bearing_sim_ros/__init__.py``).
"""

from __future__ import annotations

import ctypes
import ctypes.util
import os

#: blocks up to this size (bytes) come from the heap, not from fresh mappings
MMAP_THRESHOLD = 64 << 20
#: free memory kept at the heap's top (bytes) before it goes back to the kernel
TRIM_THRESHOLD = 256 << 20
#: mallopt's parameter numbers (glibc malloc.h)
_M_TRIM_THRESHOLD, _M_MMAP_THRESHOLD = -1, -3
_state = {"configured": None}


def configure() -> bool:
    """Set glibc's mmap and trim thresholds (once); True when they were set."""
    if _state["configured"] is not None:
        return _state["configured"]
    done = False
    if os.environ.get("BEARING_SIM_MALLOC", "") != "default":
        libc = _glibc()
        if libc is not None:
            done = bool(libc.mallopt(_M_MMAP_THRESHOLD, MMAP_THRESHOLD)) and bool(
                libc.mallopt(_M_TRIM_THRESHOLD, TRIM_THRESHOLD))
    _state["configured"] = done
    return done


def _glibc():
    """The process's C library if it is glibc (it has gnu_get_libc_version), else None."""
    try:
        libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6")
        libc.gnu_get_libc_version  # noqa: B018 (only glibc has it)
        libc.mallopt.argtypes = (ctypes.c_int, ctypes.c_int)
        libc.mallopt.restype = ctypes.c_int
        return libc
    except (OSError, AttributeError):
        return None


__all__ = ["MMAP_THRESHOLD", "TRIM_THRESHOLD", "configure"]
