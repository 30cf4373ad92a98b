"""Read a bag's sample stream back and summarize it (used by ``make run``)."""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .generate import ACCEL, IMPACTS, INFO
from .cdr import decode_pointcloud2, decode_string
from .reader import iter_messages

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
        step = np.round(self.widths[:-1] * 1e9 / self.rate).astype(np.int64)
        return int(np.sum(np.abs(np.diff(self.stamps) - step) > 1))

    @property
    def span(self) -> float:
        if not len(self.stamps):
            return 0.0
        return (self.stamps[-1] - self.stamps[0]) * 1e-9 + self.widths[-1] / self.rate


def read_stream(bag: str | Path, max_samples: int = 4_000_000) -> StreamRecord:
    """The sample stream of a bag (the first ``max_samples`` samples are kept)."""
    info, stamps, widths, h, n, it, imf = {}, [], [], [], [], [], []
    kept = 0
    for topic, msg in iter_messages(bag, topics=[INFO, ACCEL, IMPACTS]):
        if topic == INFO and not info:
            info = json.loads(decode_string(msg.data))
        elif topic == ACCEL:
            stamp, _, rows = decode_pointcloud2(msg.data)
            stamps.append(stamp)
            widths.append(len(rows))
            if kept < max_samples:
                h.append(rows["housing_accel"].astype(np.float64))
                n.append(rows["n_lz"].copy())
                kept += len(rows)
        elif topic == IMPACTS:
            stamp, _, rows = decode_pointcloud2(msg.data)
            it.append(stamp)
            imf.append(float(rows["force"][0]))
    cat = (lambda a, dt: np.concatenate(a) if a else np.zeros(0, dtype=dt))
    return StreamRecord(info, np.array(stamps, dtype=np.int64), np.array(widths, dtype=np.int64),
                        cat(h, np.float64), cat(n, np.uint8), np.array(it, dtype=np.int64),
                        np.array(imf))


def spectral_peaks(x: np.ndarray, rate: float, f_max: float, count: int = 5
                   ) -> list[tuple[float, float]]:
    """The ``count`` strongest local maxima (Hz, amplitude m/s^2) of the Hann-windowed
    amplitude spectrum below ``f_max``."""
    from ..monitor.analysis import amplitude_spectrum

    if x.size < 16:
        return []
    f, spec = amplitude_spectrum(x, rate)
    sel = np.flatnonzero((f > 0) & (f <= f_max))
    s = spec[sel]
    is_peak = (s[1:-1] > s[:-2]) & (s[1:-1] >= s[2:])
    idx = sel[1:-1][is_peak]
    idx = idx[np.argsort(spec[idx])[::-1][:count]]
    return [(float(f[i]), float(spec[i])) for i in sorted(idx, key=lambda i: -spec[i])]
