"""The figures that compare two records of a bearing (a real rig's and the simulator's):
rms, kurtosis, crest factor, the spread of the energy above 1 kHz and the envelope
spectrum's lines over its floor at the fault frequency, 1X and FTF (benchmarks/
cwru_compare.py, docs/validation.md "A real machine"). The envelope and its floor are the
monitor's (monitor/diagnosis.py): band by spectral kurtosis above 10 x BPFO, floor the
median of the envelope spectrum from FTF/2 to 2.2x the highest fault line.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .analysis import amplitude_spectrum, envelope, kurtosis, spectral_kurtosis_band
from .diagnosis import FaultFrequencies, envelope_floor, peak_near


@dataclass(frozen=True)
class Signature:
    rms: float
    kurtosis: float
    crest: float
    energy_hz: tuple[float, float, float]   # 10 / 50 / 90 % of the energy above 1 kHz
    env_fault: float                        # envelope line / floor at the fault frequency
    env_1x: float
    env_ftf: float
    band: tuple[float, float]


def signature(x: np.ndarray, rate: float, fr: FaultFrequencies, fault_hz: float,
              above: float = 1000.0) -> Signature:
    x = np.asarray(x, dtype=np.float64) - np.mean(x)
    rms = float(np.sqrt(np.mean(x * x)))
    p = np.abs(np.fft.rfft(x)) ** 2
    f = np.fft.rfftfreq(x.size, 1.0 / rate)
    sel = f > above
    c = np.cumsum(p[sel])
    c /= c[-1]
    q = tuple(float(f[sel][min(np.searchsorted(c, v), sel.sum() - 1)]) for v in (0.1, 0.5, 0.9))
    lines, band = envelope_lines(x, rate, fr, (fault_hz, fr.shaft, fr.ftf))
    return Signature(rms, kurtosis(x), float(np.max(np.abs(x)) / rms), q, *lines, band)


def envelope_lines(x: np.ndarray, rate: float, fr: FaultFrequencies, lines_hz
                   ) -> tuple[list[float], tuple[float, float]]:
    """The envelope spectrum's largest value within the slip search about each of
    ``lines_hz`` over its floor (the monitor's band by spectral kurtosis above 10 BPFO,
    diagnosis.envelope_floor, diagnosis.peak_near), and the band."""
    band = spectral_kurtosis_band(x, rate, 10.0 * fr.bpfo)
    fe, se = amplitude_spectrum(envelope(x, rate, band), rate)
    floor = envelope_floor(fe, se, fr)
    return [peak_near(fe, se, f0)[1] / floor for f0 in lines_hz], band


__all__ = ["Signature", "envelope_lines", "signature"]
