"""A preview of the stream that viewers plot as it stands (Foxglove's Plot panel, PlotJuggler).

Both plot one number per message against its time; a PointCloud2 block carries thousands of
samples in one binary buffer, which neither can plot (docs/interfaces.md). The preview is a
decimated copy at ``preview_rate`` (node setting; 0: off) as geometry_msgs/Vector3Stamped
messages, one per preview sample, stamped at its acquisition time:

- ``~/preview/accel``: x = housing_accel, y = shaft_accel (m/s^2), z = n_lz, the DAQ sample
  at the preview instant (every m-th sample, m = daq_rate / preview_rate);
- ``~/preview/peak``: over the same m samples, x = max |housing_accel|, y = max |shaft_accel|,
  z = RMS of housing_accel: what decimation would hide (the impacts);
- ``~/preview/impacts``: one per impact at its contact time, x = F_imp (N), y = striking
  velocity (m/s), z = ball number.

The intervals follow the absolute sample index, so the preview does not depend on how the
stream is cut into blocks. It is for eyes: analysis reads ``~/accel``.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from .tables import Table, sample_offset_ns

#: fields of a preview row (x, y, z of Vector3Stamped)
PREVIEW_DTYPE = np.dtype([("x", "<f8"), ("y", "<f8"), ("z", "<f8")])


@dataclass(frozen=True)
class PreviewTables:
    accel: list[Table]
    peak: list[Table]
    impacts: list[Table]


class Preview:
    """Stateful: feed every block of a segment in order (:meth:`blocks`)."""

    def __init__(self, rate: Fraction, preview_rate: float) -> None:
        self.rate, self.rate_hz = rate, preview_rate
        self.every = max(1, int(round(float(rate) / preview_rate)))
        # the open interval's samples (kept whole, so that its figures do not depend on where
        # blocks cut it: a running sum would round differently)
        self._h: list[np.ndarray] = []
        self._s: list[np.ndarray] = []
        self._first_k = 0  # segment index of the open interval's first sample

    def blocks(self, tables: list[Table], origin_ns: int,
               first_k: list[int]) -> tuple[list[Table], list[Table]]:
        """Preview rows of sample blocks; ``first_k`` is each block's first sample index
        within the segment. The whole intervals inside a block are reduced at once (a 2-D
        view of them: numpy's pairwise sum along each row is the 1-D one, so the figures are
        those of the interval alone, bit for bit, tested against the chunking)."""
        accel, peak = [], []
        m = self.every
        for table, k0 in zip(tables, first_k):
            rows = table.rows
            n = len(rows)
            h = rows["housing_accel"].astype(np.float64)
            s = rows["shaft_accel"].astype(np.float64)
            js = np.arange((-k0) % m, n, m)  # the samples at k % m == 0
            if js.size:
                out = np.empty(js.size, dtype=PREVIEW_DTYPE)
                out["x"], out["y"], out["z"] = h[js], s[js], rows["n_lz"][js]
                accel += self._tables(origin_ns, k0 + js, out)
            # peaks over intervals [i m, (i + 1) m): close each one that ends in this block
            start = 0
            first_end = (m - 1 - k0) % m  # the first j with (k0 + j + 1) % m == 0
            if first_end < n:
                self._open(k0)
                if self._h:  # the interval began in an earlier block
                    self._h.append(h[:first_end + 1])
                    self._s.append(s[:first_end + 1])
                    hh, ss = np.concatenate(self._h), np.concatenate(self._s)
                else:
                    hh, ss = h[:first_end + 1], s[:first_end + 1]
                if self._first_k % m == 0:  # a whole interval (a preview started within
                    # one gives no row for it)
                    one = np.empty(1, dtype=PREVIEW_DTYPE)
                    one[0] = (np.max(np.abs(hh)), np.max(np.abs(ss)), np.sqrt(np.mean(hh * hh)))
                    peak += self._tables(origin_ns, np.array([k0 + first_end + 1 - m]), one)
                self._h, self._s = [], []
                start = first_end + 1
                whole = (n - start) // m  # the intervals that lie inside this block
                if whole:
                    hw = h[start:start + whole * m].reshape(whole, m)
                    sw = s[start:start + whole * m].reshape(whole, m)
                    out = np.empty(whole, dtype=PREVIEW_DTYPE)
                    out["x"] = np.max(np.abs(hw), axis=1)
                    out["y"] = np.max(np.abs(sw), axis=1)
                    out["z"] = np.sqrt(np.mean(hw * hw, axis=1))
                    peak += self._tables(origin_ns, k0 + start + m * np.arange(whole), out)
                    start += whole * m
            if start < n:
                self._open(k0 + start)
                self._h.append(h[start:])
                self._s.append(s[start:])
        return accel, peak

    def _tables(self, origin_ns: int, ks: np.ndarray, rows: np.ndarray) -> list[Table]:
        """One table per row (a view of ``rows``), stamped at its sample index."""
        rate = self.rate
        return [Table(origin_ns + sample_offset_ns(k, rate), rows[i:i + 1])
                for i, k in enumerate(ks.tolist())]

    def _open(self, k: int) -> None:
        if not self._h:
            self._first_k = k

    def restart(self) -> None:
        """A new segment: the open interval is dropped."""
        self._h, self._s = [], []



def impact_preview(impacts: list[Table]) -> list[Table]:
    """One Vector3 per impact: force, velocity, ball."""
    out = []
    for t in impacts:
        rows = np.empty(1, dtype=PREVIEW_DTYPE)
        r = t.rows[0]
        rows[0] = (float(r["force"]), float(r["velocity"]), float(r["ball"]))
        out.append(Table(t.stamp_ns, rows))
    return out
