"""The machine's rotor-borne harmonics (daq/rotor.py, transmission.rotor_harmonics): lines at
the shaft's orders and nowhere else, their rms the parameter's, none aliased, the same
samples whatever the chunking, a bad order range refused."""

import numpy as np
import pytest

from bearing_sim_ros.daq.parameters import DaqParameters
from bearing_sim_ros.daq.transmission import TransmissionPath
from bearing_sim_ros.errors import ParameterError

SHAFT_HZ = 30.0
ON = {"transmission.rotor_harmonics": 0.3, "transmission.rotor_harmonics_low": 10,
      "transmission.rotor_harmonics_high": 25, "transmission.seed": 5}


def _path(upd, rate):
    return TransmissionPath(DaqParameters().with_updates(upd).transmission, rate)


def _run(rate, seconds=1.0, upd=ON, chunks=None):
    n = int(round(seconds * rate))
    theta = 2.0 * np.pi * SHAFT_HZ * np.arange(n) / rate + 0.3
    path = _path(upd, rate)
    assert path.enabled and path.needs_shaft_angle
    edges = [0, *(chunks or []), n]
    return np.concatenate([path.apply(np.zeros(b - a), theta[a:b])
                           for a, b in zip(edges[:-1], edges[1:])]), path


def test_lines_at_the_orders_with_the_rms_given():
    """Over 1 s (30 turns: every order a whole number of periods) the rms is 0.3 m/s^2 to
    1e-9, and the spectrum (1 Hz bins) holds all but 1e-12 of its power at 300-750 Hz in
    steps of 30 Hz."""
    rate = 12000.0
    y, path = _run(rate)
    assert np.sqrt(np.mean(y * y)) == pytest.approx(0.3, rel=1e-9)
    p = np.abs(np.fft.rfft(y)) ** 2
    f = np.fft.rfftfreq(y.size, 1.0 / rate)
    lines = np.isin(np.round(f).astype(int), np.arange(10, 26) * 30)
    assert p[~lines].sum() < 1e-12 * p.sum()
    # each line's amplitude is its draw (A_k): the parameter's pattern, not a flat comb
    amp = 2.0 * np.sqrt(p[lines]) / y.size
    assert amp == pytest.approx(path._harmonics.amplitudes, rel=1e-9)


def test_no_harmonic_aliases():
    """At 1010 Hz the orders at or above 0.45 of the rate (454.5 Hz: 16X = 480 Hz and up)
    are left out from the second sample on (the stream's first has no step to judge by and
    keeps all): the samples are orders 10-15 alone, to 1e-12 m/s^2, and the spectrum holds
    nothing outside 300-450 Hz but the first sample's part."""
    rate = 1010.0
    y, path = _run(rate)
    h = path._harmonics
    theta = 2.0 * np.pi * SHAFT_HZ * np.arange(y.size) / rate + 0.3
    k = np.arange(10, 16)[:, None]
    want = (h._c[:6, None] * np.cos(k * theta) - h._s[:6, None] * np.sin(k * theta)).sum(0)
    assert np.max(np.abs(y[1:] - want[1:])) < 1e-12
    k = np.arange(10, 26)[:, None]
    first = (h._c[:, None] * np.cos(k * theta[:1]) - h._s[:, None] * np.sin(k * theta[:1]))
    assert y[0] == pytest.approx(first.sum(), abs=1e-12)


def test_any_chunking_gives_the_same_samples():
    whole, _ = _run(12000.0)
    parts, _ = _run(12000.0, chunks=[1, 2, 500, 4097, 11000])
    assert np.array_equal(whole, parts)


def test_the_seed_draws_another_pattern_and_off_by_default():
    a, _ = _run(12000.0)
    b, _ = _run(12000.0, upd={**ON, "transmission.seed": 6})
    assert not np.allclose(a, b) and np.std(b) == pytest.approx(0.3, rel=1e-9)
    assert not _path({}, 12000.0).enabled


def test_an_empty_order_range_is_refused_by_name():
    with pytest.raises(ParameterError, match="rotor_harmonics_high"):
        DaqParameters().with_updates({**ON, "transmission.rotor_harmonics_low": 30})
