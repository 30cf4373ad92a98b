"""The measures of the rig's path in benchmarks/cwru_floor.py and cwru_events.py --decay
(docs/validation.md, "The path and the floor measured from the records"), on signals whose
answer is known: a band's median density is its broadband level whatever lines stand in it,
the strongest lines are found at their frequencies with their share of the power, and a
single mode's ring dies in 1 / (zeta 2 pi f_n)."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
from scipy import signal

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))
import cwru_events  # noqa: E402
import cwru_floor  # noqa: E402

RATE = 12000.0


def test_the_floor_is_the_broadband_level_whatever_lines_stand_in_it():
    """White noise of density D (one-sided, (m/s^2)/sqrt(Hz)) plus lines 30x its rms: every
    band's median within 10 % of D (Welch's average of 2 Hz bins over 10 s: each bin's
    spread is about 1/sqrt(20) of its mean, and a few line bins among hundreds do not move
    the median)."""
    rng = np.random.default_rng(3)
    density = 2e-3
    n = int(10 * RATE)
    x = rng.normal(0.0, density * math.sqrt(RATE / 2.0), n)
    t = np.arange(n) / RATE
    amplitude = 30.0 * x.std() * math.sqrt(2.0)
    for hz in (360.0, 1436.5, 4144.5, 4264.0):
        x += amplitude * np.sin(2 * np.pi * hz * t)
    levels = cwru_floor.floor(x, RATE)
    assert len(levels) == 6  # the bands below 6 kHz
    for v in levels:
        assert abs(v / density - 1.0) < 0.10


def test_the_strongest_lines_are_found_with_their_share_of_the_power():
    """Two tones of powers 2 and 1 over a weak floor: found at their frequencies (within a
    0.5 Hz bin), with shares 2/3 and 1/3 of the power within 2 %; their rms
    sqrt(2 + 1) within 2 %."""
    rng = np.random.default_rng(4)
    n = int(10 * RATE)
    t = np.arange(n) / RATE
    x = (2.0 * np.sin(2 * np.pi * 4144.5 * t) + math.sqrt(2.0) * np.sin(2 * np.pi * 4264.0 * t)
         + rng.normal(0.0, 1e-3, n))
    f, p = cwru_floor.spectrum(x, RATE, 0.5)
    found = sorted(cwru_floor.lines(f, p, 3900.0, 4500.0, 2))
    assert [round(hz * 2) / 2 for hz, _ in found] == [4144.5, 4264.0]
    assert abs(found[0][1] - 2.0 / 3.0) < 0.02 and abs(found[1][1] - 1.0 / 3.0) < 0.02
    assert abs(cwru_floor.line_rms(f, p, [4144.5, 4264.0]) / math.sqrt(3.0) - 1.0) < 0.02


def test_the_ring_dies_in_the_modes_time():
    """Impulses at 107 Hz through one mode at 3.3 kHz of damping ratio zeta (an
    impulse-invariant oscillator), a weak floor: the median ring's e-folding time in its
    tail (1/e -> 1/e^2) within 15 % of 1 / (zeta 2 pi f_n) for zeta = 0.03 and 0.05 (1.6
    and 0.96 ms: longer than the band's 0.4 ms resolution, shorter than a quarter of the
    9.3 ms period, whose last 40 % is the floor). A longer ring reads short (zeta = 0.01,
    4.8 ms: under 3 ms), so the measure orders the damping but saturates below about 0.02.
    The rms between the strikes over the rms after them follows the ring's decay."""
    rng = np.random.default_rng(5)
    n = int(6 * RATE)
    pulses = np.zeros(n)
    pulses[(np.arange(0.01, 5.9, 1.0 / 107.0) * RATE).astype(int)] = 1.0
    fn = 3300.0
    tails = {}
    for zeta in (0.01, 0.03, 0.05):
        w = 2 * np.pi * fn
        wd = w * math.sqrt(1 - zeta ** 2)
        r = math.exp(-zeta * w / RATE)
        b = [0.0, r * math.sin(wd / RATE)]
        a = [1.0, -2.0 * r * math.cos(wd / RATE), r * r]
        x = signal.lfilter(b, a, pulses) + rng.normal(0.0, 1e-3, n)
        first, tail, contrast, between = cwru_events.decay(x, RATE, 107.0)
        tails[zeta] = tail
        assert contrast > (3.0 if zeta < 0.02 else 10.0)
        # the ring's rms over T/2 .. 7T/8 over its rms over 0 .. T/4, for a ring
        # A exp(-t / tau): within 10 % of the integral's ratio where the ring is still
        # there (zeta = 0.01); under 0.1 where it has died (the FFT band's own skirt)
        tau, period = 1.0 / (zeta * w), 1.0 / 107.0
        far = (math.exp(-period / tau) - math.exp(-1.75 * period / tau)) / (0.375 * period)
        near = (1.0 - math.exp(-0.5 * period / tau)) / (0.25 * period)
        if zeta < 0.02:
            assert abs(between / math.sqrt(far / near) - 1.0) < 0.10
        else:
            assert between < 0.1
        if zeta > 0.02:
            assert abs(tail / (1e3 / (zeta * w)) - 1.0) < 0.15
    assert tails[0.01] < 3.0
    assert tails[0.05] < tails[0.03] < tails[0.01]
