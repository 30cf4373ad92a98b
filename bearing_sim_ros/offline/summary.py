"""Spectral peaks of a recorded stream (the run summary of ``make run``)."""

from __future__ import annotations

import numpy as np

from ..monitor.analysis import amplitude_spectrum


def spectral_peaks(x: np.ndarray, rate: float, f_max: float, count: int = 5
                   ) -> list[tuple[float, float]]:
    """The ``count`` strongest local maxima (Hz, amplitude m/s^2) of the Hann-windowed
    amplitude spectrum below ``f_max``."""
    if x.size < 16:
        return []
    f, spec = amplitude_spectrum(x, rate)
    sel = np.flatnonzero((f > 0) & (f <= f_max))
    s = spec[sel]
    is_peak = (s[1:-1] > s[:-2]) & (s[1:-1] >= s[2:])
    idx = sel[1:-1][is_peak]
    idx = idx[np.argsort(spec[idx])[::-1][:count]]
    return [(float(f[i]), float(spec[i])) for i in sorted(idx, key=lambda i: -spec[i])]
