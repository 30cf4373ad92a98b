"""The machine's rotor-borne harmonics at the sensor (``transmission.rotor_harmonics``; off
by default).

A running motor vibrates at harmonics of its shaft's rate beyond the bearing's own
signal: the rotor's slots and bars, the coupling, the fan, the load (Randall, Vibration-
based Condition Monitoring, 2011, Sec. 2.2; ISO 20816-1 measures them as the machine's
vibration below 1 kHz). The CWRU rig's records hold 0.3-40 % of their power in 0-1 kHz,
almost all of it in lines at shaft harmonics 10-25X and at 360 Hz (docs/validation.md, the
part below 1 kHz), which the bearing's model has none of. They are modelled as

    a_r(t) = sum_{k = k_lo .. k_hi} A_k cos(k theta_s(t) + phi_k),

theta_s the shaft angle of the sample, the amplitudes A_k Rayleigh and the phases phi_k
uniform draws of ``transmission.seed`` (another machine, another pattern), scaled so that
the sum's rms is ``rotor_harmonics``. Added at the sensor after the path (a structure's
vibration reaching it through its own route, like ``band_noise``), at the path's rate; at
each sample a harmonic at or above 0.45 of that rate (k times the shaft's step since the
sample before at or above 0.9 pi) is left out, so that none aliases. A function of each
sample's shaft angle and the one before it (carried across chunks), so any chunking gives
the same samples.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .parameters import Transmission

#: the SeedSequence word of the harmonics' draws (transmission.py's noises use 7 and 8)
STREAM = 9


@njit(cache=True, nogil=True)
def _add_harmonics(angles, k0, amp_c, amp_s, last, out):
    """out[i] += sum_j (amp_c[j] cos((k0 + j) th) - amp_s[j] sin((k0 + j) th)) for th =
    angles[i], the harmonics turned from cos, sin of k0 th by the rotation by th, those
    with (k0 + j) |th - th_before| >= 0.9 pi left out; ``last`` the angle of the sample
    before the chunk (NaN: none, the stream's first sample keeps every harmonic). Returns
    the chunk's last angle."""
    m = amp_c.shape[0]
    prev = last
    for i in range(out.shape[0]):
        th = angles[i]
        step = abs(th - prev) if prev == prev else 0.0
        prev = th
        c1, s1 = math.cos(th), math.sin(th)
        ck, sk = math.cos(k0 * th), math.sin(k0 * th)
        acc = 0.0
        k = k0
        for j in range(m):
            if k * step >= 0.9 * math.pi:
                break
            acc += amp_c[j] * ck - amp_s[j] * sk
            ck, sk = ck * c1 - sk * s1, sk * c1 + ck * s1
            k += 1.0
        out[i] += acc
    return prev


class RotorHarmonics:
    """Stateful: the harmonics of ``config``, added chunk by chunk in order."""

    def __init__(self, config: Transmission) -> None:
        self.level = float(config.rotor_harmonics)
        k0, k1 = int(config.rotor_harmonics_low), int(config.rotor_harmonics_high)
        rng = np.random.default_rng([int(config.seed), STREAM])
        amps = rng.rayleigh(size=k1 - k0 + 1)
        phases = rng.uniform(0.0, 2.0 * math.pi, size=k1 - k0 + 1)
        amps *= self.level / max(math.sqrt(0.5 * float(np.sum(amps * amps))), 1e-300)
        self.k0 = k0
        self.amplitudes = amps
        self._c = amps * np.cos(phases)
        self._s = amps * np.sin(phases)
        self._last = math.nan

    @property
    def enabled(self) -> bool:
        return self.level > 0.0

    def add(self, shaft_angle: np.ndarray, out: np.ndarray) -> None:
        """``out`` += the harmonics at the samples' shaft angles (rad)."""
        self._last = _add_harmonics(np.asarray(shaft_angle, dtype=np.float64), float(self.k0),
                                    self._c, self._s, self._last, out)


__all__ = ["RotorHarmonics", "STREAM"]
