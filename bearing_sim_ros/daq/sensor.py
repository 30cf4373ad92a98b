"""Accelerometer and ADC model: sensitivity, noise, bias, range with clipping, quantization.

Off by default (an ideal sensor). When on, a sample a (m/s^2) becomes
    v = S (a + bias + n),  n ~ N(0, (noise_density sqrt(fs / 2))^2)
clipped to +/- adc_range volts and quantized to adc_bits, then reported in m/s^2 as
v / S. The noise is white over the DAQ's band (0 .. fs/2), so its RMS scales with the
square root of the rate; the generator is seeded and draws one value per sample in
order, so any chunking gives the same samples.
"""

from __future__ import annotations

import numpy as np

from .parameters import Sensor


class SensorModel:
    """Stateful: one per channel; ``config`` is the DAQ's ``sensor.*`` parameters."""

    def __init__(self, config: Sensor, sample_rate: float, stream: int = 0) -> None:
        self.config = config
        self.sample_rate = float(sample_rate)
        self.noise_rms = config.noise_density * np.sqrt(self.sample_rate / 2.0)
        self._rng = np.random.Generator(np.random.PCG64([config.seed, stream]))
        self._lsb = 2.0 * config.adc_range / (2 ** config.adc_bits)

    def apply(self, accel: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(measured m/s^2, clipped flags) for ideal accelerations ``accel``."""
        c = self.config
        if not c.enabled:
            return accel, np.zeros(accel.shape, dtype=bool)
        noise = self._rng.standard_normal(accel.shape[0]) * self.noise_rms
        v = c.sensitivity * (accel + c.bias + noise)
        top = c.adc_range - self._lsb
        clipped = (v > top) | (v < -c.adc_range)
        v = np.clip(v, -c.adc_range, top)
        v = np.round(v / self._lsb) * self._lsb
        return v / c.sensitivity, clipped
