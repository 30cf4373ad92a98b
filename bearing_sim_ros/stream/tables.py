"""Stamped tables: the rows of a PointCloud2 (a numpy structured array) and the time of
their first row, and the stamp arithmetic of docs/interfaces.md."""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from .contract import BLOCK_DTYPE, IMPACT_DTYPE


@dataclass(frozen=True)
class Table:
    stamp_ns: int
    rows: np.ndarray


def sample_offset_ns(k: int, rate: Fraction) -> int:
    """k / rate in integer nanoseconds, rounded half up (exact rational arithmetic)."""
    return (2 * k * 1_000_000_000 * rate.denominator + rate.numerator) // (2 * rate.numerator)


def history_depth(rate: float, chunk_period: float, max_block_samples: int,
                  seconds: float = 2.0) -> int:
    """Blocks in ``seconds`` of stream (at least 10): the QoS depth of ~/accel, offered by
    the node and written into offline bags."""
    block_dt = min(max_block_samples, max(1, int(float(rate) * chunk_period))) / float(rate)
    return max(10, math.ceil(seconds / block_dt - 1e-9))


def block_rows(housing: np.ndarray, shaft: np.ndarray, n_lz: np.ndarray,
               clipped: np.ndarray) -> np.ndarray:
    """The rows of one sample block (the channels of contract.BLOCK_FIELDS)."""
    rows = np.empty(housing.shape[0], dtype=BLOCK_DTYPE)
    rows["housing_accel"] = housing
    rows["shaft_accel"] = shaft
    rows["n_lz"] = n_lz
    rows["clipped"] = clipped
    return rows


def impact_row(ball: int, force: float, x_cmax: float, velocity: float,
               duration: float) -> np.ndarray:
    """The one row of an impact message (contract.IMPACT_FIELDS)."""
    rows = np.empty(1, dtype=IMPACT_DTYPE)
    rows[0] = (ball, force, x_cmax, velocity, duration)
    return rows
