"""Anti-aliasing resampler: response on sines, chunk invariance, exact sample counts."""

import math

import numpy as np
import pytest

from bearing_sim_ros.daq.resampler import Resampler
from bearing_sim_ros.errors import ParameterError

FIN = 2_000_000.0
RATES = [640.0, 12e3, 25.6e3, 48e3, 51.2e3, 102.4e3, 2e6, 44.1e3, 12347.0]


def amplitude(y, f, fs, skip):
    """Least-squares amplitude of a sine of frequency f in y (after ``skip`` samples)."""
    t = np.arange(y.size) / fs
    a = np.column_stack([np.sin(2 * np.pi * f * t), np.cos(2 * np.pi * f * t)])[skip:]
    c, *_ = np.linalg.lstsq(a, y[skip:], rcond=None)
    return float(np.hypot(*c))


def through(rate, f, seconds):
    r = Resampler(FIN, rate)
    n = int(seconds * FIN)
    x = np.sin(2 * np.pi * f * np.arange(n) / FIN)
    return r.process(x), r


@pytest.mark.parametrize("rate", [640.0, 51.2e3, 102.4e3])
def test_passband_flat_to_045_fs(rate):
    # delta-sigma-like: flat within 0.01 dB from DC to 0.45 fs
    seconds = max(0.05, 200 / rate)
    for frac in (0.02, 0.1, 0.25, 0.4, 0.45):
        y, r = through(rate, frac * rate, seconds)
        a = amplitude(y, frac * rate, rate, skip=2 * 32 + 2)
        assert 20 * math.log10(a) == pytest.approx(0.0, abs=0.01), frac


@pytest.mark.parametrize("rate", [640.0, 51.2e3, 102.4e3])
def test_alias_rejection_above_055_fs(rate):
    # anything that would fold into 0..0.45 fs is rejected by at least 90 dB
    seconds = max(0.05, 200 / rate)
    for frac in (0.55, 0.6, 0.8, 1.0, 1.37, 3.3):
        f = frac * rate
        if f >= FIN / 2:
            continue
        y, r = through(rate, f, seconds)
        rms = np.sqrt(np.mean(y[2 * 32 + 2:] ** 2))
        assert 20 * math.log10(rms * math.sqrt(2) + 1e-300) < -90.0, frac


def test_identity_at_input_rate():
    r = Resampler(FIN, 2e6)
    x = np.random.default_rng(1).standard_normal(1000)
    np.testing.assert_array_equal(r.process(x), x)
    assert r.lookahead == 0


@pytest.mark.parametrize("multistage", [True, False])
@pytest.mark.parametrize("rate", RATES)
def test_chunking_changes_nothing(rate, multistage):
    rng = np.random.default_rng(7)
    x = rng.standard_normal(int(0.03 * FIN) + 12345)
    whole = Resampler(FIN, rate, multistage=multistage).process(x)
    r = Resampler(FIN, rate, multistage=multistage)
    cuts = np.sort(rng.integers(0, x.size, size=25))
    parts = [r.process(p) for p in np.split(x, cuts)]
    np.testing.assert_array_equal(np.concatenate(parts), whole)


@pytest.mark.parametrize("multistage", [True, False])
@pytest.mark.parametrize("rate", RATES)
def test_exact_sample_count(rate, multistage):
    # once the input covers [0, T) plus the lookahead, the samples with t_k < T are out:
    # exactly round(T fs) when T fs is whole, and no more, whatever the chunking
    r = Resampler(FIN, rate, multistage=multistage)
    T = 0.025
    k_expected = math.ceil(T * rate - 1e-9)
    n_in = int(round(T * FIN)) + r.lookahead
    chunk = 777
    got = 0
    for start in range(0, n_in, chunk):
        got += r.process(np.zeros(min(chunk, n_in - start))).size
    assert got == k_expected == r.n_out
    assert r.outputs_available(n_in) == k_expected
    # one more input sample never releases more than the next instant allows
    assert r.process(np.zeros(1)).size <= 1


@pytest.mark.parametrize("multistage", [True, False])
def test_long_run_no_drift(multistage):
    # 10 s at 51.2 kHz in 20 ms chunks: sample k at t = k / fs comes out once the input
    # reaches lookahead samples past it, so 20e6 inputs release exactly the k with
    # floor(k R) + lookahead <= 20e6 - 1 (R = 625/16), whatever the chunking
    from fractions import Fraction

    r = Resampler(FIN, 51.2e3, multistage=multistage)
    chunk = np.zeros(40_000)
    total = sum(r.process(chunk).size for _ in range(500))
    last = 20_000_000 - 1 - r.lookahead
    expected = math.floor((last + 1) / Fraction(625, 16) - Fraction(1, 10**9)) + 1
    assert total == expected == r.outputs_available(500 * 40_000)
    assert r.lookahead == (1250 if not multistage else r.lookahead)
    assert 511_900 < total < 512_000


def test_rate_above_input_rate_rejected():
    with pytest.raises(ParameterError, match="daq_rate"):
        Resampler(FIN, 4e6)


@pytest.mark.parametrize("multistage", [True, False])
def test_delay_free_alignment(multistage):
    # an impulse at input sample n0 peaks at the output sample nearest n0 / R; at an output
    # instant the band-limited impulse is a sinc sampled at its zeros: the neighbours vanish
    # to the filter's accuracy (1e-6 of the peak; exactly symmetric for the single stage)
    rate = 51.2e3
    r = Resampler(FIN, rate, multistage=multistage)
    x = np.zeros(int(0.02 * FIN))
    n0 = 10_000  # = output sample 256 exactly (R = 625/16)
    x[n0] = 1.0
    y = r.process(x)
    assert int(np.argmax(y)) == 256
    assert y[256] == pytest.approx(rate / FIN, rel=1e-5)
    assert abs(y[255]) < 1e-6 * y[256] and abs(y[257]) < 1e-6 * y[256]
    if not multistage:
        assert y[255] == pytest.approx(y[257], rel=1e-9)  # linear phase: symmetric


def test_exact_phases_for_usual_rates_only():
    # every usual rate has a small ratio denominator: all its phases are tabulated
    for rate in (640.0, 12e3, 25.6e3, 48e3, 51.2e3, 102.4e3, 44.1e3):
        assert Resampler(FIN, rate).exact
    # ratio 2e6/12347: the single stage rounds its phases (docs/daq.md); the cascade's
    # fractional stage, at a ratio 80 times smaller, tabulates them all
    odd = Resampler(FIN, 12347.0, multistage=False)
    assert not odd.exact and odd.phases < odd.up
    assert Resampler(FIN, 12347.0).exact
