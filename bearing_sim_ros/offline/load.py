"""Load a recorded bag from Python: every channel, the impacts, stream_info, segments, gaps.

    from bearing_sim_ros import load_bag, iter_blocks
    rec = load_bag("bags/default_20261213_173436")
    rec.housing_accel, rec.shaft_accel, rec.n_lz, rec.clipped   # every sample, in order
    rec.t                      # acquisition time of every sample, s from the first one
    rec.impacts["force"]       # one row per impact (ball, force, x_cmax, velocity, duration)
    rec.gaps                   # [(stamp_ns, missing samples)] inside a segment
    for block in iter_blocks("bags/huge"):   # a bag too large for memory, block by block
        block.stamp_ns, block.rows["housing_accel"]

Both read through the one decoding loop of ``offline.readback``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Iterator

import numpy as np

from ..errors import StreamError
from ..stream import contract
from .readback import BLOCK, IMPACT, INFO, gaps_within_segments, iter_stream

#: per-sample channels of a recording, with their dtypes (the block table's)
CHANNELS = tuple((n, c) for n, c, _ in contract.BLOCK_FIELDS)


@dataclass(frozen=True)
class Block:
    stamp_ns: int            # acquisition time of the first row
    rows: np.ndarray         # contract.BLOCK_DTYPE
    segment: int             # the stream segment it belongs to (stream_info)


@dataclass(frozen=True)
class Segment:
    segment: int
    origin_ns: int           # stamp of the segment's first sample
    first_sample: int        # its index in the node's count of samples


@dataclass
class Recording:
    info: dict               # the last stream_info
    stamps_ns: np.ndarray    # stamp of every sample (int64 ns)
    housing_accel: np.ndarray
    shaft_accel: np.ndarray
    n_lz: np.ndarray
    clipped: np.ndarray
    impact_stamps_ns: np.ndarray
    impacts: np.ndarray      # contract.IMPACT_DTYPE rows
    segments: list[Segment] = field(default_factory=list)
    gaps: list[tuple[int, int]] = field(default_factory=list)

    @property
    def rate(self) -> float:
        return float(self.info["sample_rate_hz"])

    @property
    def t(self) -> np.ndarray:
        """Acquisition time of every sample (s) from the first sample."""
        if not self.stamps_ns.size:
            return np.zeros(0)
        return (self.stamps_ns - self.stamps_ns[0]) * 1e-9

    def __len__(self) -> int:
        return int(self.housing_accel.shape[0])


def _segment_of(origins: list[Segment], stamp: int) -> int:
    seg = origins[0].segment if origins else 0
    for s in origins:
        if s.origin_ns <= stamp:
            seg = s.segment
    return seg


def iter_blocks(bag: str | Path) -> Iterator[Block]:
    """Every sample block of a bag in file order, with its segment; memory stays one block."""
    origins: list[Segment] = []
    for kind, stamp, payload in iter_stream(bag):
        if kind == INFO:
            origins.append(Segment(payload.get("segment", 0), payload.get("segment_origin_ns", 0),
                                   payload.get("segment_first_sample", 0)))
            origins.sort(key=lambda s: s.origin_ns)
        elif kind == BLOCK:
            yield Block(stamp, payload, _segment_of(origins, stamp))


def load_bag(bag: str | Path, progress: Callable[[float], None] | None = None) -> Recording:
    """The whole recording of a bag in memory (every sample, every channel); ``progress``
    gets the fraction read."""
    info: dict = {}
    segments: dict[int, Segment] = {}
    blocks: list[tuple[int, np.ndarray]] = []
    impacts: list[tuple[int, np.ndarray]] = []
    for kind, stamp, payload in iter_stream(bag, progress=progress):
        if kind == INFO:
            info = payload
            s = Segment(payload.get("segment", 0), payload.get("segment_origin_ns", 0),
                        payload.get("segment_first_sample", 0))
            segments[s.segment] = s
        elif kind == BLOCK:
            blocks.append((stamp, payload))
        elif kind == IMPACT:
            impacts.append((stamp, payload))
    if not info:
        raise StreamError(f"{bag} has no {contract.STREAM_INFO.absolute()}: not a bearing_sim "
                          "bag")
    rate = float(info["sample_rate_hz"])
    blocks.sort(key=lambda b: b[0])
    impacts.sort(key=lambda b: b[0])
    origins = sorted(segments.values(), key=lambda s: s.origin_ns)
    gaps = gaps_within_segments([(s, len(r), _segment_of(origins, s)) for s, r in blocks],
                                rate)
    stamps = [s + np.round(np.arange(len(r)) * 1e9 / rate).astype(np.int64) for s, r in blocks]

    def cat(parts, dtype):
        return np.concatenate(parts) if parts else np.zeros(0, dtype=dtype)

    columns = {n: cat([r[n] for _, r in blocks], c) for n, c in CHANNELS}
    return Recording(info, cat(stamps, np.int64), columns["housing_accel"],
                     columns["shaft_accel"], columns["n_lz"], columns["clipped"],
                     np.array([s for s, _ in impacts], dtype=np.int64),
                     cat([r for _, r in impacts], contract.IMPACT_DTYPE), origins, gaps)
