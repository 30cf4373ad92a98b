"""Gaussian white noise, compiled: the machine's and the sensor's noise at up to 2 MHz and a
damaged ball's rough rolling need tens of millions of normal deviates per second of signal,
where numpy's generator costs 10-16 ns each on this project's machine (issue 27).

The uniform bits come from xoshiro256** (Blackman & Vigna, "Scrambled linear pseudorandom
number generators", ACM TOMS 47 (2021) 36), its four words of state seeded from a
``numpy.random.SeedSequence`` of the caller's seed words; the normal deviates from them by
the ziggurat method of Marsaglia & Tsang (J. Stat. Softw. 5 (2000) 8), with 256 layers and
Marsaglia's exact tail beyond r: one 64-bit draw per deviate in 98.8 % of the cases (8 bits
choose the layer, one the sign, 53 the abscissa). The tables are computed here from the
layers' equal areas. A stream is a pure function of its seed words and of how many deviates
it has given: drawing in any chunks gives the same sequence (tested), and the statistics
are the normal distribution's (tested: moments, quantiles).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

#: layers of the ziggurat, and its base layer's right edge r and common area v (N = 256)
LAYERS = 256
_R = 3.6541528853610088
_V = 4.92867323399e-3


def _tables() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """x[i] (layer i spans 0 .. x[i], x[0] = v / f(r) the base's equivalent width, x[1] = r,
    x[LAYERS] = 0), f(x[i]), and x[i + 1] / x[i] (the fast path's acceptance)."""
    f = lambda x: math.exp(-0.5 * x * x)  # noqa: E731 (the unnormalised density)
    x = np.zeros(LAYERS + 1)
    x[0] = _V / f(_R)
    x[1] = _R
    for i in range(2, LAYERS):
        x[i] = math.sqrt(-2.0 * math.log(_V / x[i - 1] + f(x[i - 1])))
    x[LAYERS] = 0.0
    fx = np.array([f(v) for v in x])
    return x, fx, x[1:] / x[:-1]


_X, _FX, _RATIO = _tables()


@njit(cache=True)
def _rotl(x, k):
    return (x << np.uint64(k)) | (x >> np.uint64(64 - k))


@njit(cache=True)
def _step(s0, s1, s2, s3):
    """xoshiro256**: the next 64 bits and the advanced state, on values (registers)."""
    result = _rotl(s1 * np.uint64(5), 7) * np.uint64(9)
    t = s1 << np.uint64(17)
    s2 ^= s0
    s3 ^= s1
    s1 ^= s2
    s0 ^= s3
    s2 ^= t
    s3 = _rotl(s3, 45)
    return result, s0, s1, s2, s3


@njit(cache=True)
def _next(s):
    """xoshiro256**: the next 64 bits of state s (4 uint64, advanced in place)."""
    result, s[0], s[1], s[2], s[3] = _step(s[0], s[1], s[2], s[3])
    return result


@njit(cache=True)
def _uniform(s):
    """A uniform deviate in (0, 1) (53 bits, never 0)."""
    return ((_next(s) >> np.uint64(11)) + np.uint64(1)) * (1.0 / 9007199254740993.0)


@njit(cache=True, nogil=True)
def fill_normal(s, out, x, fx, ratio):
    """out[:] = standard normal deviates from state s (advanced in place). The state is kept
    in registers (stored back around the rare draws of the slow paths) and the sign is
    applied by a multiplication, not a branch that fails half the time: 2.2 against 6.7 ns
    a deviate here, the same bits."""
    scale = 1.0 / 9007199254740992.0  # 2^-53
    r = x[1]
    s0, s1, s2, s3 = s[0], s[1], s[2], s[3]
    for k in range(out.shape[0]):
        while True:
            bits, s0, s1, s2, s3 = _step(s0, s1, s2, s3)
            i = np.intp(bits & np.uint64(0xFF))
            u = np.float64(np.int64(bits >> np.uint64(11))) * scale
            if u < ratio[i]:  # inside the layer's rectangle under the next one
                z = u * x[i]
                break
            s[0], s[1], s[2], s[3] = s0, s1, s2, s3
            if i == 0:  # the tail beyond r (Marsaglia 1964)
                while True:
                    a = -math.log(_uniform(s)) / r
                    b = -math.log(_uniform(s))
                    if b + b > a * a:
                        break
                z = r + a
                s0, s1, s2, s3 = s[0], s[1], s[2], s[3]
                break
            z = u * x[i]
            inside = fx[i] + _uniform(s) * (fx[i + 1] - fx[i]) < math.exp(-0.5 * z * z)
            s0, s1, s2, s3 = s[0], s[1], s[2], s[3]
            if inside:
                break
        out[k] = (1.0 - 2.0 * np.float64(np.int64((bits >> np.uint64(8)) & np.uint64(1)))) * z
    s[0], s[1], s[2], s[3] = s0, s1, s2, s3


class NormalStream:
    """Standard normal deviates in order, from the seed words ``seed`` (ints)."""

    def __init__(self, *seed: int) -> None:
        words = np.random.SeedSequence([int(v) for v in seed]).generate_state(4, np.uint64)
        self._state = np.array(words, dtype=np.uint64)
        if not self._state.any():  # the one state xoshiro cannot leave
            self._state[0] = np.uint64(1)

    def fill(self, out: np.ndarray) -> np.ndarray:
        fill_normal(self._state, out, _X, _FX, _RATIO)
        return out

    def normal(self, n: int) -> np.ndarray:
        return self.fill(np.empty(int(n)))


def warm() -> None:
    """Load the compiled generator (numba reads it from its cache at its first call)."""
    NormalStream(0).normal(0)


__all__ = ["LAYERS", "NormalStream", "fill_normal", "warm"]
