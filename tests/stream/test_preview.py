"""The plottable preview: decimated samples, interval peaks and impacts, chunk-invariant."""

import numpy as np

from bearing_sim_ros.daq.parameters import DaqParameters
from bearing_sim_ros.physics.parameters import ModelParameters
from bearing_sim_ros.stream.sample_stream import SampleStream


def run(chunks, preview_rate=500.0):
    s = SampleStream(ModelParameters(), DaqParameters(daq_rate=12000.0),
                     preview_rate=preview_rate)
    blocks, out = [], {"accel": [], "peak": [], "impacts": []}
    for n in chunks:
        b, _ = s.step(n)
        blocks += b
        for k in out:
            out[k] += getattr(s.last_preview, k)
    return blocks, out


def test_preview_is_the_stream_decimated_with_its_peaks():
    blocks, out = run([40000] * 10)
    h = np.concatenate([b.rows["housing_accel"] for b in blocks]).astype(np.float64)
    m = 24  # 12 kHz / 500 Hz
    got = np.array([t.rows[0]["x"] for t in out["accel"]])
    np.testing.assert_array_equal(got, h[::m][:got.size])
    peaks = np.array([t.rows[0]["x"] for t in out["peak"]])
    expect = np.abs(h[:peaks.size * m]).reshape(-1, m).max(axis=1)
    np.testing.assert_array_equal(peaks, expect)
    rms = np.array([t.rows[0]["z"] for t in out["peak"]])
    np.testing.assert_allclose(rms, np.sqrt(np.mean(h[:peaks.size * m].reshape(-1, m) ** 2,
                                                     axis=1)), rtol=1e-12)
    step = np.diff([t.stamp_ns for t in out["accel"]])
    assert np.all(np.abs(step - 2_000_000) <= 1)  # 500 Hz on the sample timeline
    assert len(out["impacts"]) == 13 and out["impacts"][0].rows[0]["x"] > 100  # F_imp, N


def test_preview_does_not_depend_on_the_chunking():
    _, a = run([40000] * 10)
    _, b = run([13333, 7, 50000, 30000] + [40000] * 7 + [26660])
    for k in a:
        n = min(len(a[k]), len(b[k]))
        assert n > 10
        for x, y in zip(a[k][:n], b[k][:n]):
            assert x.stamp_ns == y.stamp_ns and np.array_equal(x.rows, y.rows)


def test_no_preview_by_default():
    s = SampleStream(ModelParameters(), DaqParameters(daq_rate=12000.0))
    s.step(40000)
    assert s.preview is None and not s.last_preview.accel
