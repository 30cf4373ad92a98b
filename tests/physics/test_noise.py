"""The compiled normal deviates (physics/noise.py): the normal distribution's statistics,
a pure function of the seed and the count, any chunking the same sequence."""

import numpy as np
import pytest
from scipy import stats

from bearing_sim_ros.physics.noise import NormalStream


def test_moments_and_distribution_are_the_normal_ones():
    """4 million deviates: mean 0 +-0.002, variance 1 +-0.003, skewness 0 +-0.005, kurtosis
    3 +-0.01 (five standard errors), a Kolmogorov-Smirnov p-value above 1e-3, and the tail
    beyond the ziggurat's base layer (|z| > 3.654) as often as the normal law says (+-16 %:
    five standard errors of its 1,032 expected counts; 40 million deviates gave -0.2)."""
    x = NormalStream(5).normal(4_000_000)
    assert abs(x.mean()) < 0.002
    assert x.var() == pytest.approx(1.0, abs=0.003)
    assert abs(stats.skew(x)) < 0.005
    assert stats.kurtosis(x, fisher=False) == pytest.approx(3.0, abs=0.01)
    assert stats.kstest(x, "norm").pvalue > 1e-3
    tail = 3.6541528853610088
    assert np.mean(np.abs(x) > tail) == pytest.approx(2 * stats.norm.sf(tail), rel=0.16)


def test_successive_deviates_are_uncorrelated():
    x = NormalStream(9, 1).normal(1_000_000)
    for lag in (1, 2, 7, 64):
        assert abs(np.corrcoef(x[:-lag], x[lag:])[0, 1]) < 0.005


def test_any_chunking_gives_the_same_sequence_and_seeds_differ():
    whole = NormalStream(3, 7).normal(10_000)
    s = NormalStream(3, 7)
    parts = np.concatenate([s.normal(n) for n in (1, 999, 0, 4000, 5000)])
    assert np.array_equal(whole, parts)
    assert np.array_equal(whole, NormalStream(3, 7).normal(10_000))
    assert not np.array_equal(whole, NormalStream(3, 8).normal(10_000))
