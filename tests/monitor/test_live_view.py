"""The analyser's screen (monitor/live_view.py; issue 28): spectra tables with their
frequency axis and the fault frequencies marked, at fixed periods of the stream's stamps,
whatever the chunking."""

import json

import numpy as np
import pytest

from bearing_sim_ros.config.scenario import load_scenario
from bearing_sim_ros.monitor.diagnosis import SEARCH
from bearing_sim_ros.monitor.live_view import (
    MARKS,
    SpectrumView,
    ViewWorker,
    peak_hold,
    report_json,
)
from bearing_sim_ros.stream.sample_stream import SampleStream


def _stream(rate=12000.0):
    sc = load_scenario(["config/default.yaml"], [f"daq_rate={rate}"])
    st = SampleStream(sc.model, sc.daq, origin_ns=0, max_block_samples=5000)
    return st, json.loads(st.info("f", {"scenario": "t", "time_mode": "fast"}))


@pytest.fixture(scope="module")
def chunks():
    st, info = _stream()
    return list(st.run(2.6, 10000)), info  # 2.6 s in 5 ms chunks (dt 0.5 us)


def test_peak_hold_keeps_every_line_at_its_height_and_frequency():
    f = np.arange(100_000, dtype=float)
    a = np.full(f.size, 1e-3)
    a[[7, 31_337, 99_999]] = (2.0, 5.0, 3.0)
    fr, ar = peak_hold(f, a, 4096)
    assert fr.size <= 4096 + 1
    for i, v in ((7, 2.0), (31_337, 5.0), (99_999, 3.0)):
        assert v in ar and fr[list(ar).index(v)] == i


def test_views_do_not_depend_on_the_chunking(chunks):
    """Same stream, cut in 5 ms chunks or in one batch: the same views, bit for bit (the
    period ends at k x 0.5 s of the stamps, the window holds exactly 1 s)."""
    data, info = chunks
    a = SpectrumView(info, 0.5)
    va = [v for bs, im in data for v in a.add(bs, im)]
    b = SpectrumView(info, 0.5)
    vb = b.add([t for bs, _ in data for t in bs], [t for _, im in data for t in im])
    assert [v.end_ns for v in va] == [v.end_ns for v in vb] == [
        1_000_000_000, 1_500_000_000, 2_000_000_000, 2_500_000_000]
    for x, y in zip(va, vb):
        assert x.spectrum.stamp_ns == y.spectrum.stamp_ns == x.end_ns - 1_000_000_000
        np.testing.assert_array_equal(x.spectrum.rows, y.spectrum.rows)
        np.testing.assert_array_equal(x.envelope.rows, y.envelope.rows)
        assert x.report.values["kurtosis"] == y.report.values["kurtosis"]
    # latest_only draws the last period of a batch only, and draws it the same
    c = SpectrumView(info, 0.5)
    vc = c.add([t for bs, _ in data for t in bs], [t for _, im in data for t in im],
               latest_only=True)
    assert [v.end_ns for v in vc] == [2_500_000_000]
    np.testing.assert_array_equal(vc[0].envelope.rows, va[-1].envelope.rows)


def test_the_marks_sit_on_the_fault_lines(chunks):
    """The outer-race default scenario: the envelope spectrum's BPFO mark (z = 3) is its
    strongest line within the slip search about BPFO (monitor/diagnosis.py) and stands
    above 10x the envelope's median: the fault the paper's Fig. 8 shows; every mark of the
    five fault frequencies is there up to the spectrum's top."""
    data, info = chunks
    v = SpectrumView(info, 0.5)
    view = [x for bs, im in data for x in v.add(bs, im)][-1]
    rows = view.envelope.rows
    curve, mk = rows[rows["z"] == 0], rows[rows["z"] > 0]
    assert set(mk["z"]) == {c for c, *_ in MARKS}
    fr = v.analyzer.frequencies
    bpfo = mk[(mk["z"] == 3)][0]
    assert bpfo["x"] == pytest.approx(fr.bpfo, rel=1e-6)
    near = curve[np.abs(curve["x"] - fr.bpfo) <= SEARCH * fr.bpfo + 1.0]
    assert bpfo["y"] == near["y"].max()
    assert bpfo["y"] > 10 * np.median(curve["y"])
    top = view.spectrum.rows
    assert top["x"][top["z"] == 0].max() <= 0.45 * 12000.0
    rep = report_json(view)
    json.dumps(rep, allow_nan=False)  # no NaN reaches JSON
    assert rep["fault"] == view.report.diagnosis.fault and rep["window_samples"] == 12000


def test_a_worker_behind_the_stream_draws_the_newest_window(chunks):
    """The stream hands over 0.1 s at a time, faster than the views take: the worker draws
    the newest period of what waits, in order, the last one always; a backlog it cannot
    hold drops chunks, never the stream's time."""
    data, info = chunks
    batches = [([t for bs, _ in data[i:i + 20] for t in bs],
                [t for _, im in data[i:i + 20] for t in im]) for i in range(0, len(data), 20)]
    got = []
    ViewWorker.DUTY, duty = 1.0, ViewWorker.DUTY  # no rest between views: the last is drawn
    try:
        w = ViewWorker(info, 0.5, got.append)
        for bs, im in batches:
            w.submit(bs, im)
        w.close()
    finally:
        ViewWorker.DUTY = duty
    assert w.errors == [] and w.dropped == 0
    assert got and got[-1].end_ns == 2_500_000_000
    assert [v.end_ns for v in got] == sorted({v.end_ns for v in got})
    assert got[-1].report.spectra is None and got[-1].envelope.rows.size  # sent light
    ViewWorker.BACKLOG, backlog = 2, ViewWorker.BACKLOG
    try:
        w = ViewWorker(info, 0.5, lambda v: None)
        for bs, im in batches:
            w.submit(bs, im)
        w.close()
    finally:
        ViewWorker.BACKLOG = backlog
    assert w.dropped > 0 and w.errors == []
