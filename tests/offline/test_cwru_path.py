"""The measures of the rig's path in benchmarks/cwru_floor.py, cwru_events.py --decay and
--lock, and cwru_modes.py (docs/validation.md, "The path and the floor measured from the
records", "The path's modes, measured on the comb"), on signals whose answer is known: a
band's median density is its broadband level whatever lines stand in it, the strongest lines
are found at their frequencies with their share of the power, a single mode's ring dies in
1 / (zeta 2 pi f_n), the fault's comb gives back the modes and damping of the path it went
through where two beating modes make the ring's decay read fast, and impacts that keep time
with a line are told from impacts at random."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
from scipy import signal

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))
import cwru_events  # noqa: E402
import cwru_floor  # noqa: E402
import cwru_modes  # noqa: E402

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


def _strikes_through(modes, seconds: float = 10.0, seed: int = 6) -> np.ndarray:
    """Impacts at 107.4 Hz (amplitudes 1 +- 0.2, times +- 20 us) through base-excited modes
    (f_n, zeta, a: a s^2 / (s^2 + 2 zeta w s + w^2) each, the form of daq/transmission.py),
    computed at 8 x RATE (the bilinear transform's warp under 0.5 % at 3.5 kHz) and
    decimated to RATE, with a floor 1 % of the rms."""
    rng = np.random.default_rng(seed)
    fast = 8 * RATE
    n = int(seconds * fast)
    t = np.arange(0.005, seconds - 0.01, 1.0 / 107.4)
    t = t + rng.normal(0.0, 2e-5, t.size)
    pulses = np.zeros(n)
    pulses[(t * fast).astype(int)] = fast * rng.normal(1.0, 0.2, t.size)
    x = np.zeros(n)
    for fn, zeta, a in modes:
        w = 2 * np.pi * fn
        b, den = signal.bilinear([a, 0.0, 0.0], [1.0, 2 * zeta * w, w * w], fast)
        x += signal.lfilter(b, den, pulses)
    y = signal.decimate(x, 8, ftype="fir", zero_phase=True)
    return y + rng.normal(0.0, 0.01 * y.std(), y.size)


def test_the_comb_gives_back_two_beating_modes_whose_ring_reads_fast():
    """Two modes (3450 Hz, zeta 0.015; 2800 Hz, zeta 0.025; the second at -0.8 or +0.8 of
    the first): the two-mode fit of the comb within 1 % of each frequency and 15 % of each
    damping ratio, the second's amplitude ratio within 0.1; a single-mode fit of the same
    comb reads more damping than either mode has, and the median ring falls to 1/e in under
    0.8 ms where each mode alone takes 1 / (zeta w) = 3.1 and 2.3 ms (the beat's first
    null, 1 / (2 x 650 Hz) = 0.77 ms). One mode (3300 Hz, zeta 0.0127) comes back alone,
    and its ring reads slow (over 2 ms)."""
    for sign in (-1.0, 1.0):
        modes = [(3450.0, 0.015, 1.0), (2800.0, 0.025, 0.8 * sign)]
        y = _strikes_through(modes)
        hz, power = cwru_modes.comb(y, RATE, 107.4)
        two, residual = cwru_modes.fit(hz, power, 2)
        got = np.reshape(two, (-1, 3))
        for (fn, zeta, _), (gf, gz, _) in zip(modes, got):
            assert abs(gf / fn - 1.0) < 0.01 and abs(gz / zeta - 1.0) < 0.15
        assert abs(got[1, 2] / got[0, 2] - 0.8 * sign) < 0.1
        assert residual < 0.5
        one, _ = cwru_modes.fit(hz, power, 1)
        assert one[1] > 0.025
        first, _, _, _ = cwru_events.decay(y, RATE, 107.4)
        assert first < 0.8
    y = _strikes_through([(3300.0, 0.0127, 1.0)])
    one, residual = cwru_modes.fit(*cwru_modes.comb(y, RATE, 107.4), 1)
    assert abs(one[0] / 3300.0 - 1.0) < 0.01 and abs(one[1] / 0.0127 - 1.0) < 0.15
    assert residual < 0.5
    assert cwru_events.decay(y, RATE, 107.4)[0] > 2.0


def test_impacts_that_keep_time_with_a_line_are_told_from_impacts_at_random():
    """Times on a 107.4 Hz grid, one in four kept by a 29.9 Hz turn's phase (a strike chosen
    by the shaft): coherence over 0.9 at the fault frequency and over 0.5 at 1X; the same
    number of times drawn at random (n = 272): under 0.2 at both (about 2/sqrt(n), the
    largest over the search's +-2 %, some 40 independent frequencies over 10 s)."""
    rng = np.random.default_rng(7)
    grid = np.arange(0.0, 10.0, 1.0 / 107.4) + rng.normal(0.0, 2e-5, 1075)
    chosen = grid[np.cos(2 * np.pi * 29.9 * grid) > 0.7]
    assert abs(cwru_events.coherence(chosen, 107.4)[0] / 107.4 - 1.0) < 1e-3
    assert cwru_events.coherence(chosen, 107.4)[1] > 0.9
    assert cwru_events.coherence(chosen, 29.9)[1] > 0.5
    scattered = np.sort(rng.uniform(0.0, 10.0, chosen.size))
    assert chosen.size == 272
    assert cwru_events.coherence(scattered, 107.4)[1] < 0.2
    assert cwru_events.coherence(scattered, 29.9)[1] < 0.2
