"""Stateful anti-aliasing resampler from the simulator's rate 1/dt to a DAQ rate.

Like a delta-sigma DAQ's digital filter: linear phase, flat to 0.45 fs, everything that
would alias into the band rejected by about 100 dB (docs/daq.md). Two implementations of
the same response:

- the **single stage** (``multistage=False``): a windowed sinc (Kaiser beta 10.06) with
  its cutoff at the output Nyquist frequency and a transition from 0.45 fs to 0.55 fs,
  evaluated at each output instant; its cost per output grows with the decimation ratio
  (about 2,500 taps per sample at 51.2 kHz from 2 MHz);
- the **multistage** cascade (the default): one to three integer decimators (centred,
  symmetric Kaiser FIRs for 130 dB, each with its passband to 0.45 fs and its stop band
  where its output rate would fold onto 0..0.55 fs), then the same fractional stage at a
  ratio between 2 and 4, where its window is short. The factors are chosen to minimise
  the multiply-adds per second (:func:`plan`).

Output sample k is the filtered signal *at* t_k = k / fs (zero group delay): every stage is
centred on its output instant, and an output is released once the input reaches
``lookahead`` samples past it, the same rule for both: the output count is a function of
the input count only, identical for any chunking, and stamps never drift (k is an integer).
"""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
from numba import njit
from scipy import special

from ..errors import ParameterError

#: output periods covered by the filter window, each side of the output instant
HALF_WINDOW_OUTPUT_PERIODS = 32
KAISER_BETA = 10.06  # 0.1102 (100 - 8.7): about 100 dB stop band
#: the phase table is kept below this many coefficients; more phases are rounded
MAX_TABLE = 4_000_000


def design_phases(up: int, down: int, phases: int) -> tuple[np.ndarray, int]:
    """Weights (phases, 2K) of the interpolating low-pass, and K (input samples)."""
    ratio = down / up
    half = max(1, math.ceil(HALF_WINDOW_OUTPUT_PERIODS * max(1.0, ratio)))
    fc = 0.5 * min(1.0, 1.0 / ratio)  # cutoff in cycles per input sample
    m = np.arange(2 * half)
    frac = np.arange(phases)[:, None] / phases
    tau = frac + (half - 1) - m[None, :]  # distance of each tap from the output instant
    x = np.clip(tau / half, -1.0, 1.0)
    window = special.i0(KAISER_BETA * np.sqrt(1.0 - x * x)) / special.i0(KAISER_BETA)
    w = 2 * fc * np.sinc(2 * fc * tau) * window
    w /= w.sum(axis=1, keepdims=True)  # unit gain at DC for every phase
    return np.ascontiguousarray(w), half


@njit(cache=True, fastmath=True, nogil=True)
def _resample(buf, buf_start, n_in, pos_i, pos_r, q, rem, up, table, n_phase, half, out):
    """Write outputs while their window lies inside the input; return the count and the
    position (pos_i, pos_r) of the next output: input index pos_i + pos_r / up."""
    count = 0
    width = 2 * half
    while count < out.shape[0]:
        i, r = pos_i, pos_r
        if n_phase == up:
            ph = r
        else:
            ph = (r * n_phase + up // 2) // up
            if ph == n_phase:
                ph = 0
                i += 1
        if i + half >= n_in:
            break
        lo = i - half + 1 - buf_start
        w = table[ph]
        acc = 0.0
        if lo >= 0:
            seg = buf[lo:lo + width]
            for m in range(width):
                acc += seg[m] * w[m]
        else:  # the window starts before t = 0: the signal is zero there
            for m in range(-lo, width):
                acc += buf[lo + m] * w[m]
        out[count] = acc
        count += 1
        pos_i += q
        pos_r += rem
        if pos_r >= up:
            pos_r -= up
            pos_i += 1
    return count, pos_i, pos_r


class _History:
    """The input a stage's windows can still reach: ``view()`` holds absolute samples
    ``start`` .. ``n - 1``."""

    def __init__(self) -> None:
        self._store = np.zeros(0)
        self._fill = 0
        self.start = 0  # absolute index of _store[0]
        self.n = 0      # samples received

    def append(self, x: np.ndarray) -> np.ndarray:
        if self._fill + x.size > self._store.size:
            grown = np.empty(max(2 * self._store.size, self._fill + x.size))
            grown[:self._fill] = self._store[:self._fill]
            self._store = grown
        self._store[self._fill:self._fill + x.size] = x
        self._fill += x.size
        self.n += x.size
        return self._store[:self._fill]

    def keep_from(self, index: int) -> None:
        """Forget the samples before absolute ``index`` (moved down once they are half)."""
        drop = max(index, self.start) - self.start
        if drop > self._fill // 2:
            self._store[:self._fill - drop] = self._store[drop:self._fill]
            self._fill -= drop
            self.start += drop


class _Fractional:
    """The fractional stage: the windowed sinc at every output instant, ``ratio`` input
    samples per output (an exact rational)."""

    def __init__(self, ratio: Fraction) -> None:
        self.down, self.up = ratio.numerator, ratio.denominator
        probe_half = math.ceil(HALF_WINDOW_OUTPUT_PERIODS * max(1.0, float(ratio)))
        self.phases = int(min(self.up, max(1, MAX_TABLE // (2 * probe_half))))
        self._table, self.half = design_phases(self.up, self.down, self.phases)
        self._q, self._rem = divmod(self.down, self.up)
        self.reset()

    @property
    def taps(self) -> int:
        return 2 * self.half

    @property
    def exact(self) -> bool:
        return self.phases == self.up

    def reset(self) -> None:
        self._in = _History()
        self._pos_i, self._pos_r = 0, 0
        self.n_out = 0

    def process(self, x: np.ndarray, limit: int) -> np.ndarray:
        """Feed input; return the next outputs whose window it covers, at most ``limit``."""
        buf = self._in.append(x)
        out = np.empty(max(limit, 0))
        count, self._pos_i, self._pos_r = _resample(
            buf, self._in.start, self._in.n, self._pos_i, self._pos_r, self._q, self._rem,
            self.up, self._table, self.phases, self.half, out)
        self.n_out += count
        self._in.keep_from(self._pos_i - self.half)
        return out[:count]


#: stop-band attenuation of the integer stages (dB): their pass-band ripple (3e-7) leaves
#: the fractional stage's 8e-5 dB within the 1e-4 dB budget
STAGE_ATTENUATION = 130.0


def design_decimator(factor: int, rate_in: float, output_rate: float) -> np.ndarray:
    """Centred, symmetric low-pass (odd length, unit DC gain) for decimating by ``factor``
    from ``rate_in`` ahead of a DAQ at ``output_rate``: flat to 0.45 output_rate, at least
    STAGE_ATTENUATION dB down from rate_in / factor - 0.55 output_rate (what would fold onto
    0..0.55 output_rate)."""
    fp = 0.45 * output_rate / rate_in
    fs = (rate_in / factor - 0.55 * output_rate) / rate_in
    a = STAGE_ATTENUATION
    n = int(math.ceil((a - 8.0) / (2.285 * 2.0 * math.pi * (fs - fp)))) + 1
    half = n // 2 + 1
    t = np.arange(-half, half + 1, dtype=np.float64)
    fc = 0.5 * (fp + fs)
    beta = 0.1102 * (a - 8.7)
    window = special.i0(beta * np.sqrt(1.0 - (t / half) ** 2)) / special.i0(beta)
    h = 2.0 * fc * np.sinc(2.0 * fc * t) * window
    return h / h.sum()


def _cost(factors: tuple[int, ...], ratio: float, output_rate: float) -> float:
    """Multiply-adds per output sample of a cascade, from the Kaiser length formula."""
    cost, rate_in = 0.0, ratio * output_rate
    for m in factors:
        fp = 0.45 * output_rate / rate_in
        fs = (rate_in / m - 0.55 * output_rate) / rate_in
        taps = (STAGE_ATTENUATION - 8.0) / (2.285 * 2.0 * math.pi * (fs - fp))
        rate_in /= m
        cost += taps * rate_in / output_rate
    final = rate_in / output_rate
    return cost + 2.0 * math.ceil(HALF_WINDOW_OUTPUT_PERIODS * final)


def plan(ratio: Fraction, output_rate: float) -> tuple[int, ...]:
    """The integer factors (first stage first) of the cheapest cascade for ``ratio`` input
    samples per output: up to three stages, each factor 2-16, leaving the fractional stage a
    ratio of at least 2; () when the ratio is below 4 (one stage is cheapest)."""
    r = float(ratio)
    best, best_cost = (), _cost((), r, output_rate)
    if r < 4.0:
        return best

    def search(prefix: tuple[int, ...], product: int) -> None:
        nonlocal best, best_cost
        for m in range(2, 17):
            if product * m * 2 > r:
                break
            seq = prefix + (m,)
            c = _cost(seq, r, output_rate)
            if c < best_cost:
                best, best_cost = seq, c
            if len(seq) < 3:
                search(seq, product * m)

    search((), 1)
    return best


@njit(cache=True, fastmath=True, nogil=True)
def _decimate(buf, buf_start, n_in, j0, factor, h, half, out):
    """Outputs j0, j0 + 1, ... of the centred FIR h (2 half + 1 symmetric taps) at input
    index j factor, while their window lies inside the input; returns the count."""
    count = 0
    j = j0
    width = 2 * half + 1
    while count < out.shape[0]:
        c = j * factor
        if c + half >= n_in:
            break
        lo = c - half - buf_start
        acc = 0.0
        if c - half >= 0:  # a plain dot product (vectorised; folding the symmetric taps
            seg = buf[lo:lo + width]  # halves the multiplies but defeats SIMD)
            for t in range(width):
                acc += seg[t] * h[t]
        else:  # the window starts before t = 0: the signal is zero there
            for t in range(half - c, width):
                acc += h[t] * buf[lo + t]
        out[count] = acc
        count += 1
        j += 1
    return count


class _Decimator:
    """An integer stage: output j is the filtered input at index j factor."""

    def __init__(self, factor: int, taps: np.ndarray) -> None:
        self.factor, self.h = factor, np.ascontiguousarray(taps)
        self.half = (taps.size - 1) // 2
        self.reset()

    def reset(self) -> None:
        self._in = _History()
        self.n_out = 0

    def available(self, n_in: int) -> int:
        """Outputs that ``n_in`` inputs complete."""
        last = n_in - 1 - self.half
        return 0 if last < 0 else last // self.factor + 1

    def process(self, x: np.ndarray) -> np.ndarray:
        buf = self._in.append(x)
        out = np.empty(max(self.available(self._in.n) - self.n_out, 0))
        count = _decimate(buf, self._in.start, self._in.n, self.n_out, self.factor, self.h,
                          self.half, out)
        self.n_out += count
        self._in.keep_from(self.n_out * self.factor - self.half)
        return out[:count]


class Resampler:
    """One channel from ``input_rate`` to ``output_rate`` (Hz, exact rationals); the
    multistage cascade by default, the single stage with ``multistage=False``."""

    def __init__(self, input_rate: float | Fraction, output_rate: float | Fraction,
                 multistage: bool = True) -> None:
        fin, fout = Fraction(str(input_rate)), Fraction(str(output_rate))
        if fout > fin:
            raise ParameterError("daq_rate", float(fout),
                                 f"<= the simulation rate 1/dt = {float(fin):g} Hz")
        ratio = fin / fout
        self.input_rate, self.output_rate = fin, fout
        self.down, self.up = ratio.numerator, ratio.denominator
        self.identity = ratio == 1
        self.factors = plan(ratio, float(fout)) if multistage and not self.identity else ()
        self._stages = []
        rate = float(fin)
        for m in self.factors:
            self._stages.append(_Decimator(m, design_decimator(m, rate, float(fout))))
            rate /= m
        decimation = math.prod(self.factors)
        self._final = None if self.identity else _Fractional(ratio / decimation)
        if self.identity:
            self.half, self.phases = 0, 1
        else:
            self.phases = self._final.phases
            # in input samples: the fractional window (one more sample when its phases are
            # rounded), then each integer stage's half-length at its input rate
            self.half = (self._final.half + (0 if self._final.exact else 1)) * decimation
            scale = 1
            for stage in self._stages:
                self.half += stage.half * scale
                scale *= stage.factor
        self.reset()

    @property
    def exact(self) -> bool:
        """True when every output instant falls on a phase of the table (no rounding)."""
        return self.identity or self._final.exact

    @property
    def taps_per_output(self) -> float:
        """Multiply-adds per output sample (the integer stages' included)."""
        if self.identity:
            return 0.0
        cost, rate = 0.0, float(self.input_rate)
        for stage in self._stages:
            rate /= stage.factor
            cost += stage.h.size * rate / float(self.output_rate)
        return cost + self._final.taps

    @property
    def lookahead(self) -> int:
        """Input samples needed past an output instant before it comes out."""
        return self.half

    def reset(self) -> None:
        for stage in self._stages:
            stage.reset()
        if self._final is not None:
            self._final.reset()
        self._n_in = 0
        self.n_out = 0

    def outputs_available(self, n_in: int) -> int:
        """How many outputs exist in total once ``n_in`` inputs have arrived: output k is
        out once floor(k down / up) + lookahead <= n_in - 1."""
        if n_in <= 0:
            return 0
        if self.identity:
            return n_in
        last = n_in - 1 - self.half
        if last < 0:
            return 0
        return ((last + 1) * self.up - 1) // self.down + 1

    def tap_stages(self, min_rate: float) -> int:
        """How many integer stages run before a tap whose rate is at least ``min_rate``:
        the most that keep it (0: the input)."""
        k, rate = 0, float(self.input_rate)
        for i, stage in enumerate(self._stages):
            rate /= stage.factor
            if rate < min_rate:
                break
            k = i + 1
        return k

    def tap_decimation(self, stages: int) -> int:
        """Input samples per sample at the tap after ``stages`` integer stages: sample j
        there is the filtered input at index j times it (the stages are centred)."""
        return math.prod(st.factor for st in self._stages[:stages])

    def process(self, x: np.ndarray, tap=None, stages: int = 0) -> np.ndarray:
        """Feed the next input samples; return every output that became complete. With
        ``tap`` (a function of an array of samples to as many), it transforms the samples
        between the first ``stages`` integer stages and the rest, in order."""
        x = np.asarray(x, dtype=np.float64)
        self._n_in += x.size
        if self.identity:
            self.n_out += x.size
            return x.copy() if tap is None else tap(x)
        for i, stage in enumerate(self._stages):
            if tap is not None and i == stages:
                x = tap(x)
            x = stage.process(x)
        if tap is not None and stages == len(self._stages):
            x = tap(x)
        out = self._final.process(x, self.outputs_available(self._n_in) - self.n_out)
        self.n_out += out.size
        return out
