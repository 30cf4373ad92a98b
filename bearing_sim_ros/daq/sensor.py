"""Accelerometer and ADC model: sensitivity, noise, bias, range with clipping, quantization.

Off by default (an ideal sensor). When on, a sample a (m/s^2) becomes
    v = S (a + bias + n),  n ~ N(0, (noise_density sqrt(fs / 2))^2)
clipped to +/- adc_range volts and quantized to adc_bits, then reported in m/s^2 as
v / S. The noise is white over the DAQ's band (0 .. fs/2), so its RMS scales with the
square root of the rate; the generator (physics/noise.py) is seeded and draws one value per
sample in order, so any chunking gives the same samples. Compiled: at 2 MHz a channel is
two million samples a second.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ..physics.noise import NormalStream
from .parameters import Sensor


@njit(cache=True, nogil=True)
def _measure(accel, noise, rms, sensitivity, bias, top, bottom, lsb, out, clipped):
    """out = the ADC's reading of accel (+ rms noise) in m/s^2, clipped flags."""
    for i in range(accel.shape[0]):
        v = sensitivity * (accel[i] + bias + rms * noise[i])
        clipped[i] = v > top or v < bottom
        v = min(max(v, bottom), top)
        out[i] = np.rint(v / lsb) * lsb / sensitivity


class SensorModel:
    """Stateful: one per channel; ``config`` is the DAQ's ``sensor.*`` parameters."""

    def __init__(self, config: Sensor, sample_rate: float, stream: int = 0) -> None:
        self.config = config
        self.sample_rate = float(sample_rate)
        self.noise_rms = config.noise_density * np.sqrt(self.sample_rate / 2.0)
        self._noise = NormalStream(config.seed, stream)
        self._lsb = 2.0 * config.adc_range / (2 ** config.adc_bits)

    def apply(self, accel: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(measured m/s^2, clipped flags) for ideal accelerations ``accel``."""
        c = self.config
        n = accel.shape[0]
        if not c.enabled:
            return accel, np.zeros(n, dtype=bool)
        noise = self._noise.normal(n)
        out, clipped = np.empty(n), np.empty(n, dtype=np.bool_)
        _measure(np.asarray(accel, dtype=np.float64), noise, self.noise_rms, c.sensitivity,
                 c.bias,
                 c.adc_range - self._lsb, -c.adc_range, self._lsb, out, clipped)
        return out, clipped
