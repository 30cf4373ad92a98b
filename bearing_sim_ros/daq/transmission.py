"""The transmission path between the outer ring and the accelerometer, and the broadband
vibration of a running machine (``transmission.*``; off by default: the sensor reads the
housing as the paper's model gives it).

The accelerometer sits on a structure (the housing's wall, a bracket, the motor end) whose
modes the bearing's motion excites. Each mode k (frequency f_k, damping ratio zeta_k,
participation p_k) is a base-excited oscillator; its motion relative to the base follows
the housing's acceleration a through

    R_k(s) = s^2 / (s^2 + 2 zeta_k w_k s + w_k^2),   w_k = 2 pi f_k

(0 at low frequency, 1 / (2 zeta_k) at f_k, 1 above), and the sensor reads

    a_sensor = g a + sum_k p_k R_k(a),

g (``direct``) the part of the housing's own motion it sees (1: the paper's model, the
default with every p_k = 0). A running machine adds broadband vibration at the housing
(motor, fan, coupling, other bearings): white Gaussian noise of ``machine_noise``
((m/s^2)/sqrt(Hz), seeded; optionally modulated once per revolution by
``noise_modulation``, rotor-borne sources), which goes through the same path, so it shows
the structure's
resonances as a real record's floor does (McFadden & Smith 1984; Randall & Antoni 2011,
Sec. 1: the signal "is modified by the transmission path"). Applied at the simulation's
rate (1/dt, 2 MHz by default) before the
anti-aliasing filter, where the bilinear transform (prewarped at f_k) is exact to 1e-5 at
every frequency the DAQ keeps; the noise is white over that rate's band (the filter keeps
its density below 0.45 fs). Vibration that reaches the sensor through its own path
(``band_noise``: another component ringing in a band) is white noise through the band-pass
2 zeta_n w_n s / (s^2 + 2 zeta_n w_n s + w_n^2), added after the modes from its own
stream. Each mode is a compiled biquad whose state carries across chunks,
and the noise is drawn sample by sample in order: any chunking gives the same samples.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .parameters import Transmission

#: modes of transmission.* (mode1..mode3)
N_MODES = 3


def _biquad(f0: float, zeta: float, rate: float, band: bool = False
            ) -> tuple[np.ndarray, np.ndarray]:
    """(b, a) of R(s) = s^2 / (s^2 + 2 zeta w0 s + w0^2), or with ``band`` of the band-pass
    2 zeta w0 s / (s^2 + 2 zeta w0 s + w0^2) (1 at f0), by the bilinear transform prewarped
    at f0."""
    w0 = 2.0 * math.pi * f0
    c = w0 / math.tan(w0 / (2.0 * rate))  # s = c (1 - z^-1) / (1 + z^-1)
    d2, d1, d0 = 1.0, 2.0 * zeta * w0, w0 * w0
    b = (np.array([d1 * c, 0.0, -d1 * c]) if band else
         np.array([c * c, -2.0 * c * c, c * c]))
    a = np.array([d2 * c * c + d1 * c + d0, 2.0 * (d0 - d2 * c * c), d2 * c * c - d1 * c + d0])
    return b / a[0], a / a[0]


@njit(cache=True, nogil=True)
def _cascade(x, direct, gains, b, a, state, out):
    """out = direct x + sum_k gains[k] biquad_k(x), each biquad in transposed direct form II
    with its state (2 values) carried in ``state[k]``."""
    n_modes = gains.shape[0]
    for i in range(x.shape[0]):
        xi = x[i]
        acc = direct * xi
        for k in range(n_modes):
            y = b[k, 0] * xi + state[k, 0]
            state[k, 0] = b[k, 1] * xi - a[k, 1] * y + state[k, 1]
            state[k, 1] = b[k, 2] * xi - a[k, 2] * y
            acc += gains[k] * y
        out[i] = acc


class TransmissionPath:
    """Stateful: the housing acceleration at the simulation's rate, chunk by chunk."""

    def __init__(self, config: Transmission, rate: float) -> None:
        self.config, self.rate = config, float(rate)
        modes = [(getattr(config, f"mode{k}_hz"), getattr(config, f"mode{k}_damping"),
                  getattr(config, f"mode{k}_participation")) for k in range(1, N_MODES + 1)]
        self.modes = [(f, z, p) for f, z, p in modes if p != 0.0 and f < 0.45 * self.rate]
        self.direct = config.direct
        coef = [_biquad(f, z, self.rate) for f, z, _ in self.modes]
        self._gains = np.array([p for _, _, p in self.modes], dtype=np.float64)
        self._b = np.array([c[0] for c in coef]).reshape(-1, 3)
        self._a = np.array([c[1] for c in coef]).reshape(-1, 3)
        self._state = np.zeros((len(self.modes), 2))
        self.noise_rms = config.machine_noise * math.sqrt(self.rate / 2.0)
        self._rng = np.random.Generator(np.random.PCG64([config.seed, 7]))
        # the band's own source and path (an independent stream: machine_noise unchanged)
        self.band_rms = (config.band_noise * math.sqrt(self.rate / 2.0)
                         if config.band_noise_hz < 0.45 * self.rate else 0.0)
        if self.band_rms > 0.0:
            bb, ba = _biquad(config.band_noise_hz, config.band_noise_damping, self.rate, True)
            self._band_b, self._band_a = bb.reshape(1, 3), ba.reshape(1, 3)
            self._band_state = np.zeros((1, 2))
            self._band_rng = np.random.Generator(np.random.PCG64([config.seed, 8]))

    @property
    def enabled(self) -> bool:
        return (bool(self.modes) or self.noise_rms > 0.0 or self.band_rms > 0.0
                or self.direct != 1.0)

    @property
    def needs_shaft_angle(self) -> bool:
        return (self.noise_rms > 0.0 or self.band_rms > 0.0) and (
            self.config.noise_modulation > 0.0)

    def _modulation(self, shaft_angle: np.ndarray | None) -> np.ndarray | float:
        if not self.needs_shaft_angle:
            return 1.0
        if shaft_angle is None:
            raise ValueError("transmission.noise_modulation needs the shaft angle")
        phase = math.radians(self.config.noise_modulation_phase_deg)
        return 1.0 + self.config.noise_modulation * np.cos(shaft_angle - phase)

    def apply(self, x: np.ndarray, shaft_angle: np.ndarray | None = None) -> np.ndarray:
        """The sensor's reading of the housing acceleration ``x`` (one chunk, in order);
        ``shaft_angle`` (rad per sample) when the machine's vibration is modulated."""
        if not self.enabled:
            return x
        a_in = np.asarray(x, dtype=np.float64)
        mod = self._modulation(shaft_angle)
        if self.noise_rms > 0.0:
            a_in = a_in + self._rng.standard_normal(a_in.shape[0]) * self.noise_rms * mod
        out = np.empty(a_in.shape[0])
        _cascade(a_in, self.direct, self._gains, self._b, self._a, self._state, out)
        if self.band_rms > 0.0:
            n = self._band_rng.standard_normal(a_in.shape[0]) * self.band_rms * mod
            band = np.empty(a_in.shape[0])
            _cascade(n, 0.0, np.ones(1), self._band_b, self._band_a, self._band_state, band)
            out += band
        return out

    def response(self, f_hz: np.ndarray) -> np.ndarray:
        """|a_sensor / a| at f_hz (the continuous-time transmissibility)."""
        s = 2j * np.pi * np.asarray(f_hz, dtype=np.float64)
        h = np.full(s.shape, self.direct, dtype=complex)
        for f, z, p in self.modes:
            w = 2 * np.pi * f
            h += p * s * s / (s * s + 2 * z * w * s + w * w)
        return np.abs(h)


__all__ = ["N_MODES", "TransmissionPath"]
