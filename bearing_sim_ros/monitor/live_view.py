"""What an analyser's screen shows, as tables: the spectrum and the envelope spectrum of the
monitor's window with the fault frequencies marked, and the monitor's report, at a fixed
period of the stream's own timeline.

Shared by the node (``~/spectrum``, ``~/envelope_spectrum``: geometry_msgs/PolygonStamped),
its Foxglove server (live/) and ``bearing-sim record`` (the same topics in a bag), so that
a bag and the live view draw the same curves. A spectrum table is one message: row i is a
point (x = frequency in Hz, y = amplitude in m/s^2, z = 0) of the curve, then the marks
(x = k times a fault frequency, y = the spectrum's largest value within the slip search
about it, z = the mark's code in MARKS: 1 = 1X, 2 = FTF, 3 = BPFO, 4 = BPFI, 5 = 2 BSF).
Foxglove's Plot panel draws the curve as ``points[:]{z==0}`` and each mark as a series of
its own (foxglove/bearing_sim_layout.json).

The curve keeps at most ``points`` values: where the spectrum has more bins, each group of
adjacent bins is represented by its largest bin (frequency and value), so that a line stays
at its height and frequency whatever the zoom (a peak-hold reduction, as an analyser's
display does). The spectrum runs to 0.45 x the DAQ rate (below its anti-alias filter's
edge), the envelope spectrum over the fault-frequency range of the diagnosis
(monitor/diagnosis.py: FTF/2 to 2.2x the highest first fault line).

The view is computed at the end of every ``period`` of the segment's stamps (t = k period
after its origin) over the ``window`` that ends there, once that window is full: the same
blocks give the same tables, however the stream was chunked (tested).
"""

from __future__ import annotations

import math
import os
import queue
import threading
import time
from dataclasses import dataclass
from typing import Callable

import numpy as np

from ..stream.tables import Table
from .analysis import BlockAnalyzer, Report, Spectra
from .configure import analyzer_for
from .diagnosis import FaultFrequencies, fault_range_top, peak_near

#: the marks of a spectrum table: (code z, label, the frequency's name in FaultFrequencies,
#: its multiple), harmonics 1-3 of each
MARKS = ((1, "1X", "shaft", 1.0), (2, "FTF", "ftf", 1.0), (3, "BPFO", "bpfo", 1.0),
         (4, "BPFI", "bpfi", 1.0), (5, "2xBSF", "bsf", 2.0))
HARMONICS = 3
#: rows of a spectrum table: a geometry_msgs/Point32
POINT_DTYPE = np.dtype([("x", "<f4"), ("y", "<f4"), ("z", "<f4")])
#: the channels of a block the view reads (what ViewWorker sends its process)
VIEW_DTYPE = np.dtype([("housing_accel", "<f4"), ("n_lz", "u1")])
#: largest number of curve points in a table (a 1 s window at 2 MHz has 10^6 bins)
MAX_POINTS = 4096
#: top of the spectrum relative to the DAQ rate (the anti-alias filter's passband)
SPECTRUM_TOP = 0.45
#: how long closing a view process waits for its last views and its end (s)
CLOSE_WAIT = 30.0


def peak_hold(f: np.ndarray, a: np.ndarray, points: int) -> tuple[np.ndarray, np.ndarray]:
    """At most ``points`` of (f, a): each group of adjacent bins represented by its
    largest one."""
    n = f.size
    if n <= points:
        return f, a
    g = math.ceil(n / points)
    m = (n // g) * g
    idx = np.argmax(a[:m].reshape(-1, g), axis=1) + np.arange(0, m, g)
    if m < n:  # the last, shorter group
        idx = np.append(idx, m + int(np.argmax(a[m:])))
    return f[idx], a[idx]


def marks(f: np.ndarray, a: np.ndarray, fr: FaultFrequencies, top: float) -> np.ndarray:
    """The marks of a spectrum (f, a): k x each fault frequency up to ``top``, with the
    largest value within the diagnosis's search (slip) about it."""
    rows = []
    for code, _label, name, mult in MARKS:
        base = getattr(fr, name) * mult
        for k in range(1, HARMONICS + 1):
            f0 = k * base
            if 0.0 < f0 <= top:
                rows.append((f0, peak_near(f, a, f0)[1], code))
    out = np.empty(len(rows), dtype=POINT_DTYPE)
    for i, r in enumerate(rows):
        out[i] = r
    return out


def spectrum_rows(f: np.ndarray, a: np.ndarray, top: float, fr: FaultFrequencies,
                  points: int = MAX_POINTS) -> np.ndarray:
    """One spectrum table's rows: the curve up to ``top`` (z = 0), then the marks."""
    sel = f <= top
    fc, ac = peak_hold(f[sel], a[sel], points)
    mk = marks(f[sel], a[sel], fr, top)
    rows = np.empty(fc.size + mk.size, dtype=POINT_DTYPE)
    rows["x"][:fc.size], rows["y"][:fc.size], rows["z"][:fc.size] = fc, ac, 0.0
    rows[fc.size:] = mk
    return rows


@dataclass(frozen=True)
class View:
    """One period's view: the report, its spectrum and envelope-spectrum tables (stamped at
    the window's first sample; None where the report has none) and the stamp of the
    period's end."""

    report: Report
    spectrum: Table | None
    envelope: Table | None
    end_ns: int
    #: the messages made of it where it was drawn (ViewWorker's ``encode``), or None
    encoded: dict | None = None


def report_json(view: View) -> dict:
    """The report as a JSON-able dict (NaN: None): level, message, fault and evidence,
    indicators, the window."""
    r = view.report
    d = r.diagnosis
    out = {"level": r.level, "level_name": ("OK", "WARN", "ERROR")[r.level],
           "message": "; ".join(r.reasons) or "no indicator above its threshold",
           "indicators": dict(r.values), "window_start_ns": r.window_start_ns,
           "window_samples": r.window_samples, "end_ns": view.end_ns,
           "fault": d.fault if d else None,
           "fault_code": d.code if d else None,
           "fault_summary": d.summary() if d else None,
           "fault_strong": bool(d.strong) if d else None,
           "fault_score": d.score if d else None,
           "evidence": ({name: [{"name": ln.name, "expected_hz": ln.expected_hz,
                                 "found_hz": ln.found_hz, "amplitude": ln.amplitude,
                                 "ratio": ln.ratio} for ln in lines]
                         for name, lines in d.evidence.items()} if d else {})}
    return finite(out)


def finite(v):
    """``v`` with every non-finite float replaced by None (JSON has no NaN)."""
    if isinstance(v, dict):
        return {k: finite(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [finite(x) for x in v]
    if isinstance(v, float):
        return v if math.isfinite(v) else None
    return v


class SpectrumView:
    """Feed the blocks and impacts of a stream in order (:meth:`add`); every period of
    the stamps closed by a block gives a :class:`View`. ``info``: the stream_info
    (rate, parameters, segment): a new one (:meth:`describe`) starts a new analyzer."""

    def __init__(self, info: dict, period: float, window: float = 1.0, **monitor) -> None:
        self.period_ns = int(round(period * 1e9))
        self.window, self.monitor = window, monitor
        self.analyzer: BlockAnalyzer | None = None
        self.describe(info)

    def describe(self, info: dict) -> None:
        """A stream_info (parameters, segment): the window starts again with it."""
        self.analyzer = analyzer_for(info, window=self.window, exact_window=True,
                                     **self.monitor)
        self.origin_ns = int(info.get("segment_origin_ns", 0))
        self._next_ns: int | None = None

    def add(self, blocks: list[Table], impacts: list[Table], latest_only: bool = False,
            draw: bool = True) -> list[View]:
        """Blocks and impacts of the stream, in order: the views they complete
        (``latest_only``: only the last of them, the others are not computed: a live view
        that fell behind shows the newest window; ``draw`` False: none)."""
        an, out = self.analyzer, []
        for i in impacts:
            an.add_impact(i.stamp_ns)
        rate = an.rate
        if not blocks:
            return out
        last = blocks[-1]
        batch_end = last.stamp_ns + round(len(last.rows) * 1e9 / rate)
        for b in blocks:
            if self._next_ns is None:  # the first period end after this block's start
                k = (b.stamp_ns - self.origin_ns) // self.period_ns + 1
                self._next_ns = self.origin_ns + k * self.period_ns
            n = len(b.rows)
            end_ns = b.stamp_ns + round(n * 1e9 / rate)
            cut = 0
            while self._next_ns <= end_ns:  # a period ends within this block: split at it
                j = min(n, max(cut, math.ceil((self._next_ns - b.stamp_ns) * 1e-9 * rate
                                              - 1e-6)))
                self._add(b, cut, j)
                cut = j
                later = latest_only and self._next_ns + self.period_ns <= batch_end
                if draw and an.full and not later:
                    out.append(self._view(self._next_ns))
                self._next_ns += self.period_ns
            self._add(b, cut, n)
        return out

    def _add(self, b: Table, i: int, j: int) -> None:
        if j > i:
            stamp = b.stamp_ns + round(i * 1e9 / self.analyzer.rate)
            rows = b.rows[i:j]
            self.analyzer.add_block(stamp, rows["housing_accel"], rows["n_lz"])

    def _view(self, end_ns: int) -> View:
        an = self.analyzer
        r = an.report()
        sp = r.spectra
        fr = an.frequencies
        spectrum = envelope = None
        if sp is not None and fr is not None:
            t0 = r.window_start_ns
            spectrum = Table(t0, spectrum_rows(sp.f, sp.a, SPECTRUM_TOP * an.rate, fr))
            if sp.fe is not None:
                envelope = Table(t0, spectrum_rows(sp.fe, sp.ae, fault_range_top(fr), fr))
        return View(r, spectrum, envelope, end_ns)


class ViewWorker:
    """A :class:`SpectrumView` in a process of its own beside a live stream. The stream's
    thread hands it every chunk's blocks (:meth:`submit`, never blocks) and stream_info
    (:meth:`describe`); the process feeds its view in order and draws the newest period it
    completes (``latest_only``: a view that takes longer than the period skips the periods
    it could not draw instead of falling behind), taking at most DUTY of a core;
    ``on_view(view)`` gets each view (its report without the full spectra) on a thread of
    this process; ``encode(view)`` (a picklable function), run in the view's process, puts
    the messages made of it into ``view.encoded``, so that this process only sends them.

    A process, not a thread: a thread that computes starves one that often waits in C
    (the node publishing, its compiled kernels releasing the GIL; each time it gives the GIL
    up it may wait Python's 5 ms switch interval to have it back): a node at 2 MHz fell
    0.05-0.4 s behind the clock while a client watched its spectra (benchmarks/bench_live.py).
    Should the stream outrun the process by more than BACKLOG chunks, the chunk is dropped
    (counted in :attr:`dropped`): the analyzer sees the gap and starts its window again,
    the stream is never held up. The process ends with this one (it watches its parent)."""

    BACKLOG = 400
    #: the share of a core the view may take: after a view that took T seconds it draws
    #: the next no sooner than T / DUTY after the start of the last (a 1 s window at 2 MHz:
    #: 0.5-0.9 s a view, one every 1.5-2.5 s; at 51.2 kHz and below every period)
    DUTY = 0.35

    def __init__(self, info: dict, period: float, on_view: Callable[[View], None],
                 window: float = 1.0, encode: Callable[[View], dict] | None = None,
                 **monitor) -> None:
        import multiprocessing as mp

        ctx = mp.get_context("spawn")  # no fork of a process with DDS threads
        self.on_view = on_view
        self.dropped = 0
        self.errors: list[str] = []
        self._in = ctx.Queue(maxsize=self.BACKLOG)
        self._in.cancel_join_thread()  # an exit never waits on chunks for a view
        self._out = ctx.Queue()
        self._proc = ctx.Process(target=_serve, name="bearing-sim-view", daemon=True, args=(
            self._in, self._out, info, period, window, monitor, self.DUTY, os.getpid(),
            encode))
        self._proc.start()
        self._reader = threading.Thread(target=self._read, name="bearing-sim-views",
                                        daemon=True)
        self._reader.start()

    def submit(self, blocks: list[Table], impacts: list[Table]) -> None:
        if blocks or impacts:
            # what the view reads (5 of a sample's 10 bytes: 10 MB/s to pickle at 2 MHz)
            self._put(("data", [(b.stamp_ns, b.rows["housing_accel"].copy(),
                                 b.rows["n_lz"].copy()) for b in blocks],
                       [i.stamp_ns for i in impacts]))

    def describe(self, info: dict) -> None:
        self._put(("info", info, None))

    def _put(self, item) -> None:
        try:
            self._in.put_nowait(item)
        except queue.Full:
            self.dropped += 1

    def _read(self) -> None:
        while True:
            item = self._out.get()
            if item is None:
                return
            kind, body = item
            if kind == "error":
                self.errors.append(body)
            else:
                self.on_view(body)

    def close(self, wait: bool = True) -> None:
        """Every chunk handed over is drawn (latest_only) and delivered, then the process
        ends; ``wait`` False: it ends in the background (the stream's thread goes on)."""
        if not wait:
            threading.Thread(target=self.close, name="bearing-sim-view-close",
                             daemon=True).start()
            return
        if self._proc.is_alive():
            try:
                self._in.put(None, timeout=2.0)
            except queue.Full:
                pass
            # a loaded machine may take a while to start and end a spawned process: its
            # last views are waited for, not cut off (the node closes it in the background)
            self._proc.join(timeout=CLOSE_WAIT)
        if self._proc.is_alive() or self._proc.exitcode != 0:
            self._proc.kill()
            self._proc.join()
            self._out.put(None)  # the reader stops even without the process's last word
        self._reader.join(timeout=CLOSE_WAIT)


def _serve(q_in, q_out, info: dict, period: float, window: float, monitor: dict,
           duty: float, parent: int, encode) -> None:
    """The view process: batches of what waits, one per stream_info, views back."""
    from dataclasses import replace

    view = SpectrumView(info, period, window, **monitor)
    free_at = 0.0

    def feed(blocks: list, impacts: list) -> None:
        nonlocal free_at
        t0 = time.monotonic()
        tables = []
        for t, h, n in blocks:
            rows = np.empty(h.size, dtype=VIEW_DTYPE)
            rows["housing_accel"], rows["n_lz"] = h, n
            tables.append(Table(t, rows))
        try:
            if t0 < free_at:  # resting (duty): the blocks go in, no view is drawn
                view.add(tables, [Table(t, None) for t in impacts], True, draw=False)
                return
            views = view.add(tables, [Table(t, None) for t in impacts], latest_only=True)
            if views:
                free_at = t0 + (time.monotonic() - t0) / duty
            for v in views:  # without the full spectra (a 1 s window at 2 MHz: 16 MB)
                v = replace(v, report=replace(v.report, spectra=None))
                if encode is not None:
                    v = replace(v, encoded=encode(v))
                q_out.put(("view", v))
        except Exception as e:  # noqa: BLE001 - a view that fails must not stop the stream
            q_out.put(("error", f"{type(e).__name__}: {e}"))

    while True:
        try:
            items = [q_in.get(timeout=1.0)]
        except queue.Empty:
            if os.getppid() != parent:  # the stream's process is gone
                return
            continue
        while True:  # everything waiting: one batch per stream_info
            try:
                items.append(q_in.get_nowait())
            except queue.Empty:
                break
        blocks: list = []
        impacts: list = []
        for item in items:
            if item is not None and item[0] == "data":
                blocks += item[1]
                impacts += item[2]
                continue
            if blocks or impacts:  # what came before a stream_info, or the end
                feed(blocks, impacts)
                blocks, impacts = [], []
            if item is None:
                q_out.put(None)
                return
            view.describe(item[1])
        if blocks or impacts:
            feed(blocks, impacts)


__all__ = ["ViewWorker", "finite", "HARMONICS", "MARKS", "MAX_POINTS", "POINT_DTYPE",
           "SPECTRUM_TOP", "Spectra",
           "SpectrumView", "View", "marks", "peak_hold", "report_json", "spectrum_rows"]
