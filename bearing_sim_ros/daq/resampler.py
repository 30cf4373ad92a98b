"""Stateful anti-aliasing resampler from the simulator's rate 1/dt to a DAQ rate.

Like a delta-sigma DAQ's digital filter: a linear-phase low-pass (windowed sinc,
Kaiser beta 10.06 for 100 dB) with its cutoff at the output Nyquist frequency and a
transition from 0.45 fs to 0.55 fs, so the band to 0.45 fs is flat and everything
that would alias into it is rejected by about 100 dB (docs/daq.md).

Output sample k is the filtered signal *at* t_k = k / fs (zero group delay): its
window reaches ``lookahead`` input samples past t_k, so it comes out once the input
covers that far. The output count is therefore a function of the input count only,
identical for any chunking, and stamps never drift (k is an integer).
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


@njit(cache=True, fastmath=True)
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


class Resampler:
    """One channel from ``input_rate`` to ``output_rate`` (Hz, exact rationals)."""

    def __init__(self, input_rate: float | Fraction, output_rate: float | Fraction) -> None:
        fin, fout = Fraction(str(input_rate)), Fraction(str(output_rate))
        if fout > fin:
            raise ParameterError("daq_rate", float(fout),
                                 f"<= the simulation rate 1/dt = {float(fin):g} Hz")
        ratio = fin / fout
        self.input_rate, self.output_rate = fin, fout
        self.down, self.up = ratio.numerator, ratio.denominator
        self.identity = ratio == 1
        if self.identity:
            self.half, self.phases = 0, 1
            self._table = np.ones((1, 1))
        else:
            probe_half = math.ceil(HALF_WINDOW_OUTPUT_PERIODS * max(1.0, float(ratio)))
            self.phases = int(min(self.up, max(1, MAX_TABLE // (2 * probe_half))))
            self._table, self.half = design_phases(self.up, self.down, self.phases)
        self._q, self._rem = divmod(self.down, self.up)
        self.reset()

    @property
    def exact(self) -> bool:
        """True when every output instant falls on a phase of the table (no rounding)."""
        return self.phases == self.up

    @property
    def lookahead(self) -> int:
        """Input samples needed past an output instant before it can come out."""
        return self.half

    def reset(self) -> None:
        self._store = np.zeros(0)  # input history; valid part is _store[:_fill]
        self._fill = 0
        self._buf_start = 0      # absolute input index of _store[0]
        self._n_in = 0           # input samples received
        self._pos_i, self._pos_r = 0, 0
        self.n_out = 0

    def outputs_available(self, n_in: int) -> int:
        """How many outputs exist in total once ``n_in`` inputs have arrived."""
        if n_in <= 0:
            return 0
        if self.identity:
            return n_in
        # output k is out once floor(k down / up) + half <= n_in - 1 (phase rounding aside)
        last = n_in - 1 - self.half
        if last < 0:
            return 0
        return ((last + 1) * self.up - 1) // self.down + 1

    def process(self, x: np.ndarray) -> np.ndarray:
        """Feed the next input samples; return every output that became complete."""
        x = np.asarray(x, dtype=np.float64)
        if self.identity:
            self._n_in += x.size
            self.n_out += x.size
            return x.copy()
        if self._fill + x.size > self._store.size:
            grown = np.empty(max(2 * self._store.size, self._fill + x.size))
            grown[:self._fill] = self._store[:self._fill]
            self._store = grown
        self._store[self._fill:self._fill + x.size] = x
        self._fill += x.size
        buf = self._store[:self._fill]
        n_in = self._n_in + x.size
        expected = self.outputs_available(n_in) - self.n_out + 2
        out = np.empty(max(expected, 0))
        count, self._pos_i, self._pos_r = _resample(
            buf, self._buf_start, n_in, self._pos_i, self._pos_r, self._q, self._rem,
            self.up, self._table, self.phases, self.half, out)
        self.n_out += count
        self._n_in = n_in
        # keep what the next window can still reach (moved down once it is half the store)
        drop = max(self._pos_i - self.half, self._buf_start) - self._buf_start
        if drop > self._fill // 2:
            self._store[:self._fill - drop] = self._store[drop:self._fill]
            self._fill -= drop
            self._buf_start += drop
        return out[:count]
