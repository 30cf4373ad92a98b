"""Read a recorded stream back: the one decoding loop over a bag's messages.

:func:`iter_stream` yields the stream_info, sample blocks and impacts of a bag in the
order they were written; :func:`read_stream` collects them into arrays (run summary,
plots); ``offline.analyze`` feeds them to the monitor.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Iterator

import numpy as np

from ..bag.cdr import decode_pointcloud2, decode_string
from ..bag.reader import bag_metadata, iter_messages
from ..stream import contract

INFO, BLOCK, IMPACT = "info", "block", "impact"


def iter_stream(bag: str | Path, node_fqn: str = "/" + contract.NODE_NAME,
                progress: Callable[[float], None] | None = None
                ) -> Iterator[tuple[str, int, object]]:
    """(kind, stamp ns, payload): ('info', 0, dict), ('block', stamp, rows) and
    ('impact', stamp, rows), in file order; ``progress`` gets the fraction read."""
    names = {contract.STREAM_INFO.absolute(node_fqn): INFO,
             contract.ACCEL.absolute(node_fqn): BLOCK,
             contract.IMPACTS.absolute(node_fqn): IMPACT}
    total = done = 0
    if progress is not None:
        meta = bag_metadata(bag)
        total = sum(t.get("message_count", 0) for t in meta.get("topics_with_message_count", [])
                    if t.get("topic_metadata", {}).get("name") in names)
    for topic, msg in iter_messages(bag, topics=list(names)):
        if progress is not None and total:
            done += 1
            if done % 64 == 0 or done == total:
                progress(done / total)
        kind = names[topic]
        if kind == INFO:
            yield INFO, 0, contract.parse_info(decode_string(msg.data))
        else:
            stamp, _, rows = decode_pointcloud2(msg.data)
            yield kind, stamp, rows


def gaps_within_segments(blocks: list[tuple[int, int, int]], rate: float
                         ) -> list[tuple[int, int]]:
    """(stamp ns where samples are missing, how many; negative: repeated) between
    consecutive blocks (stamp ns, width, segment) of one segment, in stamp order: a new
    segment (resume, reset) starts elsewhere on purpose."""
    gaps = []
    blocks = sorted(blocks)
    for (s0, w0, g0), (s1, _, g1) in zip(blocks, blocks[1:]):
        expected = s0 + round(w0 * 1e9 / rate)
        if g0 == g1 and abs(s1 - expected) > 1:
            gaps.append((expected, int(round((s1 - expected) * 1e-9 * rate))))
    return gaps


@dataclass
class StreamRecord:
    info: dict
    stamps: np.ndarray       # first-sample stamp of every block (ns)
    widths: np.ndarray
    housing: np.ndarray      # every sample, in order (m/s^2)
    n_lz: np.ndarray
    impact_stamps: np.ndarray
    impact_force: np.ndarray

    @property
    def rate(self) -> float:
        return float(self.info["sample_rate_hz"])

    @property
    def gaps(self) -> int:
        """Breaks in the block stamps (this reader does not follow segments)."""
        return len(gaps_within_segments(
            [(int(s), int(w), 0) for s, w in zip(self.stamps, self.widths)], self.rate))

    @property
    def span(self) -> float:
        if not len(self.stamps):
            return 0.0
        return (self.stamps[-1] - self.stamps[0]) * 1e-9 + self.widths[-1] / self.rate


def read_stream(bag: str | Path, max_samples: int = 4_000_000,
                progress: Callable[[float], None] | None = None) -> StreamRecord:
    """The sample stream of a bag (the first ``max_samples`` samples are kept)."""
    info, stamps, widths, h, n, it, imf = {}, [], [], [], [], [], []
    kept = 0
    for kind, stamp, payload in iter_stream(bag, progress=progress):
        if kind == INFO and not info:
            info = payload
        elif kind == BLOCK:
            stamps.append(stamp)
            widths.append(len(payload))
            if kept < max_samples:
                h.append(payload["housing_accel"].astype(np.float64))
                n.append(payload["n_lz"].copy())
                kept += len(payload)
        elif kind == IMPACT:
            it.append(stamp)
            imf.append(float(payload["force"][0]))

    def cat(a, dt):
        return np.concatenate(a) if a else np.zeros(0, dtype=dt)

    return StreamRecord(info, np.array(stamps, dtype=np.int64), np.array(widths, dtype=np.int64),
                        cat(h, np.float64), cat(n, np.uint8), np.array(it, dtype=np.int64),
                        np.array(imf))
