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
        within the segment."""
        accel, peak = [], []
        m = self.every
        for table, k0 in zip(tables, first_k):
            rows = table.rows
            h = rows["housing_accel"].astype(np.float64)
            s = rows["shaft_accel"].astype(np.float64)
            k = k0 + np.arange(len(rows))
            nlz = rows["n_lz"]
            for j in np.flatnonzero(k % m == 0).tolist():
                accel.append(self._row(origin_ns, int(k[j]), h[j], s[j], float(nlz[j])))
            # peaks over intervals [i m, (i + 1) m): close each one that ends in this block
            start = 0
            for j in np.flatnonzero((k + 1) % m == 0).tolist():
                self._open(int(k[start]))
                if self._h:  # the interval began in an earlier block
                    self._h.append(h[start:j + 1])
                    self._s.append(s[start:j + 1])
                    hh, ss = np.concatenate(self._h), np.concatenate(self._s)
                else:  # within this block: the same samples, no copy
                    hh, ss = h[start:j + 1], s[start:j + 1]
                if self._first_k % m == 0:  # a whole interval (a preview started within
                    # one gives no row for it)
                    peak.append(self._row(origin_ns, int(k[j]) + 1 - m,
                                          float(np.max(np.abs(hh))), float(np.max(np.abs(ss))),
                                          float(np.sqrt(np.mean(hh * hh)))))
                self._h, self._s = [], []
                start = j + 1
            if start < len(rows):
                self._open(int(k[start]))
                self._h.append(h[start:])
                self._s.append(s[start:])
        return accel, peak

    def _open(self, k: int) -> None:
        if not self._h:
            self._first_k = k

    def restart(self) -> None:
        """A new segment: the open interval is dropped."""
        self._h, self._s = [], []

    def _row(self, origin_ns: int, k: int, x: float, y: float, z: float) -> Table:
        rows = np.empty(1, dtype=PREVIEW_DTYPE)
        rows[0] = (x, y, z)
        return Table(origin_ns + sample_offset_ns(k, self.rate), rows)


def impact_preview(impacts: list[Table]) -> list[Table]:
    """One Vector3 per impact: force, velocity, ball."""
    out = []
    for t in impacts:
        rows = np.empty(1, dtype=PREVIEW_DTYPE)
        r = t.rows[0]
        rows[0] = (float(r["force"]), float(r["velocity"]), float(r["ball"]))
        out.append(Table(t.stamp_ns, rows))
    return out
