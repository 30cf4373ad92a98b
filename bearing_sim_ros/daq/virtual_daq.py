"""The virtual DAQ: simulator chunks in, DAQ-rate blocks out.

Channels: housing acceleration (the accelerometer: through the transmission path and the
machine's vibration of ``transmission.*`` at the simulation's rate, anti-aliased by
:class:`Resampler`, then the sensor model), shaft acceleration (a second channel,
anti-aliased, the sensor model); N_LZ sampled (not filtered: it is a count) at the same
instants, so every block of the three is sample-aligned. Sample k
of every channel is the acquisition at t_k = k / daq_rate.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from .parameters import DaqParameters
from .resampler import Resampler
from .sensor import SensorModel
from .transmission import TransmissionPath


@dataclass(frozen=True)
class DaqBlock:
    """Consecutive DAQ samples k0 .. k0 + n - 1 of every channel."""

    k0: int
    rate: Fraction
    housing_accel: np.ndarray   # m/s^2 (float64)
    shaft_accel: np.ndarray     # m/s^2
    n_lz: np.ndarray            # balls in the load zone (int8)
    clipped: np.ndarray         # housing channel clipped by the ADC (bool)

    def __len__(self) -> int:
        return int(self.housing_accel.shape[0])

    @property
    def t0(self) -> float:
        """Acquisition time of the first sample (s)."""
        return float(Fraction(self.k0) / self.rate)

    def times(self) -> np.ndarray:
        return (self.k0 + np.arange(len(self))) / float(self.rate)


class VirtualDaq:
    """Stateful: feed every simulator chunk in order with :meth:`process`."""

    def __init__(self, params: DaqParameters, dt: float) -> None:
        fin = 1 / Fraction(str(dt))
        self.params = params
        self.rate = Fraction(str(params.daq_rate))
        self._housing = Resampler(fin, self.rate)
        self._shaft = Resampler(fin, self.rate)
        self._path = TransmissionPath(params.transmission, float(fin))
        self._sensor_h = SensorModel(params.sensor, float(self.rate), stream=0)
        self._sensor_s = SensorModel(params.sensor, float(self.rate), stream=1)
        self._nlz_buf = np.zeros(0, dtype=np.int8)
        self._nlz_start = 0
        self.n_out = 0

    @property
    def lookahead_steps(self) -> int:
        """Simulator steps needed past a sample's instant before it comes out."""
        return self._housing.lookahead

    def outputs_available(self, n_in: int) -> int:
        return self._housing.outputs_available(n_in)

    @property
    def needs_shaft_angle(self) -> bool:
        """Whether :meth:`process` needs the shaft angle of every step."""
        return self._path.needs_shaft_angle

    def process(self, housing_accel: np.ndarray, shaft_accel: np.ndarray,
                n_lz: np.ndarray, shaft_angle: np.ndarray | None = None) -> DaqBlock:
        """One simulator chunk (the next steps of the run) -> the samples it completes."""
        k0 = self.n_out
        # the structure between the ring and the sensor, at the simulation's rate
        h = self._housing.process(self._path.apply(housing_accel, shaft_angle))
        s = self._shaft.process(shaft_accel)
        n = h.shape[0]
        nlz = self._nlz_at_samples(k0, n, n_lz)
        h, clipped = self._sensor_h.apply(h)
        s, _ = self._sensor_s.apply(s)
        self.n_out += n
        return DaqBlock(k0, self.rate, h, s, nlz, clipped)

    def warm(self) -> None:
        """Load the compiled filters and the transmission path's biquads (numba: at their
        first call, a few ms each) by processing no sample: nothing changes."""
        e = np.empty(0)
        self.process(e, e, np.empty(0, dtype=np.int8), e if self.needs_shaft_angle else None)

    def _nlz_at_samples(self, k0: int, n: int, n_lz: np.ndarray) -> np.ndarray:
        """N_LZ at the step nearest to each of samples k0 .. k0 + n - 1 (every step is a
        sample at 1/dt)."""
        if self._housing.identity:
            return np.asarray(n_lz, dtype=np.int8)
        buf = np.concatenate([self._nlz_buf, np.asarray(n_lz, dtype=np.int8)])
        idx = np.floor((k0 + np.arange(n)) * (self._housing.down / self._housing.up) + 0.5)
        idx = idx.astype(np.int64) - self._nlz_start
        nlz = buf[np.clip(idx, 0, buf.size - 1)] if n else np.zeros(0, dtype=np.int8)
        keep = int(np.floor((k0 + n) * self._housing.down / self._housing.up)) - self._nlz_start
        keep = max(0, min(keep, buf.size))
        self._nlz_buf = buf[keep:].copy()
        self._nlz_start += keep
        return nlz
