"""The guard's one-pass test (physics/simulator.py: no non-finite sample leaves the
simulator), compiled: numpy's sum costs about 40 us for 1e5 samples here, and BLAS's dot,
half that, runs in two threads (the node's other core, and a dataset worker's neighbour)."""

from __future__ import annotations

from numba import njit


@njit(cache=True, nogil=True, fastmath={"reassoc", "contract"})
def sum_of_squares(a, b):
    """sum a^2 + sum b^2 in one thread, in any order (a NaN or an infinity in either, or
    a finite sample above about 1e154, makes it non-finite)."""
    s = 0.0
    for i in range(a.shape[0]):
        s += a[i] * a[i]
    for i in range(b.shape[0]):
        s += b[i] * b[i]
    return s


__all__ = ["sum_of_squares"]
