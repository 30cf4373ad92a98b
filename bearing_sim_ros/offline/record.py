"""Offline bag generation: the node's topics on a simulated timeline, without DDS.

The same :class:`~bearing_sim_ros.stream.sample_stream.SampleStream` as the node
(time_mode 'fast', t = 0 at the start) cut into the same blocks, encoded to CDR directly
and written with :class:`~bearing_sim_ros.bag.writer.BagWriter`, as fast as the machine
allows, in three stages: the physics (compiled, without the GIL) in a thread of its own,
the DAQ and the CDR encoding in the caller's, and from WRITER_THREAD_RATE on the bag writing
(compression and file writes release the GIL) in a third, each a few chunks behind the one
before (``pipeline=False``: one after the other). The bag is the same byte for byte.
"""

from __future__ import annotations

import json
import queue
import threading
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np

from ..bag import cdr
from ..bag.msgdefs import type_hash
from ..bag.options import BagOptions
from ..bag.pointfields import point_fields
from ..bag.writer import BagWriter, TopicInfo
from ..config.scenario import Scenario
from ..monitor.live_view import SpectrumView
from ..stream import contract
from ..stream.sample_stream import SampleStream
from ..stream.tables import Table, history_depth

#: topics of the node with its default name, as recorded
ACCEL, IMPACTS, INFO = (t.absolute() for t in contract.RECORDED)
PREVIEW_TOPICS = tuple(t.absolute() for t in contract.PREVIEW)
SPECTRA_TOPICS = tuple(t.absolute() for t in contract.SPECTRA)


def encode_table(table: Table, frame_id: str) -> bytes:
    rows = table.rows
    sec, nsec = divmod(table.stamp_ns, 1_000_000_000)
    return cdr.encode_pointcloud2(int(sec), int(nsec), frame_id, 1, int(rows.shape[0]),
                                  point_fields(rows.dtype), False, rows.dtype.itemsize,
                                  rows.dtype.itemsize * rows.shape[0], np.ascontiguousarray(rows),
                                  True)


def encode_vector3(table: Table, frame_id: str) -> bytes:
    """A preview row (stream/preview.py) as geometry_msgs/Vector3Stamped CDR."""
    r = table.rows[0]
    sec, nsec = divmod(table.stamp_ns, 1_000_000_000)
    return cdr.encode_vector3_stamped(int(sec), int(nsec), frame_id, float(r["x"]),
                                      float(r["y"]), float(r["z"]))


def encode_polygon(table: Table, frame_id: str) -> bytes:
    """A spectrum table (monitor/live_view.py) as geometry_msgs/PolygonStamped CDR."""
    sec, nsec = divmod(table.stamp_ns, 1_000_000_000)
    return cdr.encode_polygon_stamped(int(sec), int(nsec), frame_id,
                                      np.ascontiguousarray(table.rows))


def topics(accel_depth: int, preview: bool = False, spectra: bool = False
           ) -> list[TopicInfo]:
    """The node's recorded topics with the QoS it offers (docs/interfaces.md)."""
    out = []
    for spec in (contract.RECORDED + (contract.PREVIEW if preview else ())
                 + (contract.SPECTRA if spectra else ())):
        qos = spec.qos if spec is not contract.ACCEL else spec.qos.with_depth(accel_depth)
        out.append(TopicInfo(spec.absolute(), spec.type, (qos,), type_hash(spec.type)))
    return out


@dataclass(frozen=True)
class GenerationResult:
    path: Path
    simulated: float
    elapsed: float
    samples: int
    blocks: int
    impacts: int


#: chunks the stream may run ahead of the writer
PIPELINE_DEPTH = 4
#: DAQ rate (Hz) from which the bag writing gets a thread of its own: at 2 MHz compression
#: and writes take as long as the physics; at 51.2 kHz a third thread only contends for the
#: GIL (benchmarks/bench_record.py: 0.87x against 0.65x of the physics there)
WRITER_THREAD_RATE = 250_000
#: messages the writer thread may have waiting
WRITER_QUEUE = 32


def _chunks(stream: SampleStream, duration: float, chunk_steps: int, pipeline: bool):
    """(blocks, impacts, preview tables) of each chunk of the run, in order; with
    ``pipeline`` the physics runs in a producer thread up to PIPELINE_DEPTH chunks ahead and
    the DAQ here, beside the encoding and writing."""
    def delivered(chunk):
        bs, im = stream.deliver(chunk)
        return bs, im, stream.last_preview if stream.preview is not None else None

    if not pipeline:
        for chunk in stream.chunks(duration, chunk_steps):
            yield delivered(chunk)
        return
    q: queue.Queue = queue.Queue(maxsize=PIPELINE_DEPTH)
    stop = threading.Event()
    done = object()

    def worker():
        try:
            for item in stream.chunks(duration, chunk_steps):
                while not stop.is_set():
                    try:
                        q.put(item, timeout=0.1)
                        break
                    except queue.Full:
                        continue
                if stop.is_set():
                    return
            q.put(done)
        except BaseException as e:  # handed to the consumer, raised there
            q.put(e)

    thread = threading.Thread(target=worker, name="bearing-sim-stream", daemon=True)
    thread.start()
    try:
        while True:
            item = q.get()
            if item is done:
                break
            if isinstance(item, BaseException):
                raise item
            yield delivered(item)
    finally:
        stop.set()
        thread.join()


class _WriterThread:
    """BagWriter.write in a thread of its own, in order (compression and file writes release
    the GIL); its first error is raised on the next write or at :meth:`finish`, and what was
    written before it stays (the caller closes the bag)."""

    def __init__(self, writer: BagWriter) -> None:
        self.writer = writer
        self.error: BaseException | None = None
        # short: what a kill -9 loses is what the queue holds besides the chunk in progress
        # (256 messages held 1.7 s of a 2 MHz stream; 32 about 0.2 s, no slower)
        self._q: queue.Queue = queue.Queue(maxsize=WRITER_QUEUE)
        self._thread = threading.Thread(target=self._run, name="bearing-sim-writer",
                                        daemon=True)
        self._thread.start()

    def _run(self) -> None:
        while True:
            item = self._q.get()
            if item is None:
                return
            if self.error is None:
                try:
                    self.writer.write(*item)
                except BaseException as e:  # raised in the caller's thread
                    self.error = e

    def write(self, *args) -> None:
        if self.error is not None:
            raise self.error
        self._q.put(args)

    def finish(self) -> None:
        """Wait for every write; raise the first error if one failed."""
        if self._thread.is_alive():
            self._q.put(None)
            self._thread.join()
        if self.error is not None:
            raise self.error


def generate(out: Path, scenario: Scenario, duration: float, *,
             options: BagOptions | None = None,
             progress: Callable[[float], None] | None = None,
             pipeline: bool = True) -> GenerationResult:
    """Write ``duration`` seconds of the scenario's stream into a new bag at ``out``."""
    model, daq, node = scenario.model, scenario.daq, scenario.node
    stream = SampleStream(model, daq, max_block_samples=node.max_block_samples, origin_ns=0,
                          preview_rate=node.preview_rate)
    chunk_steps = max(1, int(round(node.chunk_period / model.dt)))
    opts = options or BagOptions()
    opts.custom_data.setdefault("scenario", node.scenario)
    opts.custom_data.setdefault("generator", "bearing-sim record (offline, simulated time)")
    bag = BagWriter(out, opts)
    t0 = time.perf_counter()
    samples = blocks = impacts = 0
    frame_id = node.frame_id
    writer: BagWriter | _WriterThread = bag
    try:
        for info in topics(history_depth(stream.rate, node.chunk_period, node.max_block_samples),
                           preview=node.preview_rate > 0, spectra=node.spectrum_period > 0):
            bag.add_topic(info)
        text = stream.info(frame_id, {"scenario": node.scenario, "time_mode": "fast"})
        bag.write(INFO, cdr.encode_string(text), 0, 0)
        # the node's ~/spectrum and ~/envelope_spectrum: every period, none skipped
        view = (SpectrumView(json.loads(text), node.spectrum_period)
                if node.spectrum_period > 0 else None)
        if pipeline and stream.rate >= WRITER_THREAD_RATE:
            writer = _WriterThread(bag)
        target = int(round(duration / model.dt)) + stream.lookahead_steps
        done = 0
        for bs, im, pv in _chunks(stream, duration, chunk_steps, pipeline):
            for b in bs:
                writer.write(ACCEL, encode_table(b, frame_id), b.stamp_ns, b.stamp_ns, blocks)
                samples += len(b.rows)
                blocks += 1
            for i in im:
                writer.write(IMPACTS, encode_table(i, frame_id), i.stamp_ns, i.stamp_ns, impacts)
                impacts += 1
            if pv is not None:
                for topic, tables in zip(PREVIEW_TOPICS, (pv.accel, pv.peak, pv.impacts)):
                    for t in tables:
                        writer.write(topic, encode_vector3(t, frame_id), t.stamp_ns, t.stamp_ns)
            for v in (view.add(bs, im) if view is not None else ()):
                for topic, t in zip(SPECTRA_TOPICS, (v.spectrum, v.envelope)):
                    if t is not None:  # logged at the window's end, when it is known
                        writer.write(topic, encode_polygon(t, frame_id), v.end_ns, t.stamp_ns)
            done = min(target, done + chunk_steps)
            if progress:
                progress(done / target)
    finally:
        try:
            if isinstance(writer, _WriterThread):
                writer.finish()
        finally:
            bag.close()
    return GenerationResult(out, duration, time.perf_counter() - t0, samples, blocks, impacts)
