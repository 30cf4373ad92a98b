"""The virtual DAQ: simulator chunks in, DAQ-rate blocks out.

Channels: housing acceleration (the accelerometer: anti-aliased by :class:`Resampler`,
through the transmission path and the machine's vibration of ``transmission.*`` where the
cascade's rate is still TAP_MARGIN times the band it must be exact in (daq/transmission.py;
the simulation's rate when no stage is), then the sensor model), shaft acceleration (a
second channel, anti-aliased, the sensor model); N_LZ sampled (not filtered: it is a count)
at the same instants, so every block of the three is sample-aligned. Sample k
of every channel is the acquisition at t_k = k / daq_rate.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from .parameters import DaqParameters
from .resampler import Resampler
from .sensor import SensorModel
from .transmission import TAP_MARGIN, TransmissionPath, exact_band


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
        self._path, self._tap_stages = self._transmission(params, fin)
        #: simulator steps per sample of the path (the shaft angles it reads are those of
        #: the steps that are multiples of it: Simulator.shaft_angle_output)
        self.shaft_angle_stride = self._housing.tap_decimation(self._tap_stages)
        self._angles = np.zeros(0)
        self._sensor_h = SensorModel(params.sensor, float(self.rate), stream=0)
        self._sensor_s = SensorModel(params.sensor, float(self.rate), stream=1)
        self._nlz_buf = np.zeros(0, dtype=np.int8)
        self._nlz_start = 0
        self.n_out = 0

    def _transmission(self, params: DaqParameters, fin: Fraction
                      ) -> tuple[TransmissionPath, int]:
        """The path at the deepest stage of the housing's cascade whose rate is TAP_MARGIN
        times its exact band, fitted there; at the simulation's rate if there is none (or
        a section cannot be fitted within its tolerance)."""
        config = params.transmission
        stages = self._housing.tap_stages(TAP_MARGIN * exact_band(config, params.daq_rate))
        if stages > 0 and TransmissionPath(config, float(fin)).enabled:
            rate = float(fin) / self._housing.tap_decimation(stages)
            try:
                return TransmissionPath(config, rate, 0.55 * params.daq_rate), stages
            except ValueError:
                pass
        return TransmissionPath(config, float(fin)), 0

    @property
    def tap_rate(self) -> float:
        """The rate (Hz) at which the transmission path runs."""
        return self._path.rate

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
        # the structure between the ring and the sensor, at its tap of the cascade
        if self._path.enabled:
            if shaft_angle is not None:
                self._angles = np.concatenate([self._angles, shaft_angle])
            h = self._housing.process(housing_accel, self._through_path, self._tap_stages)
        else:
            h = self._housing.process(housing_accel)
        s = self._shaft.process(shaft_accel)
        n = h.shape[0]
        nlz = self._nlz_at_samples(k0, n, n_lz)
        h, clipped = self._sensor_h.apply(h)
        s, _ = self._sensor_s.apply(s)
        self.n_out += n
        return DaqBlock(k0, self.rate, h, s, nlz, clipped)

    def _through_path(self, x: np.ndarray) -> np.ndarray:
        """The path over the tap's next samples, with their shaft angles (the ones the
        simulator gave for those steps, kept until the cascade's stages release them)."""
        if not self._path.needs_shaft_angle:
            return self._path.apply(x)
        n = x.shape[0]
        angles, self._angles = self._angles[:n], self._angles[n:]
        return self._path.apply(x, angles)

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
