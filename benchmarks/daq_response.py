"""Measured response of the virtual DAQ's anti-aliasing filter, on sines (docs/daq.md).

    .venv/bin/python benchmarks/daq_response.py

For each rate: the worst gain deviation over 0..0.45 fs, the gain at 0.49 fs (transition
band), and the worst leakage of an input above 0.55 fs (up to the simulator's Nyquist, 1 MHz).
"""

from __future__ import annotations

import math
import time

import numpy as np

from bearing_sim_ros.daq.resampler import Resampler

FIN = 2e6


def gain(rate: float, f: float) -> float:
    r = Resampler(FIN, rate)
    seconds = max(0.05, 300 / rate)
    n = int(seconds * FIN)
    y = r.process(np.sin(2 * np.pi * f * np.arange(n) / FIN + 0.7))
    t = np.arange(y.size) / rate
    skip = 70
    if f > rate / 2:  # aliased: measure the RMS, whatever frequency it folded to
        return float(np.sqrt(2 * np.mean(y[skip:] ** 2)))
    a = np.column_stack([np.sin(2 * np.pi * f * t + 0.7), np.cos(2 * np.pi * f * t + 0.7)])[skip:]
    c, *_ = np.linalg.lstsq(a, y[skip:], rcond=None)
    return float(np.hypot(*c))


def main() -> None:
    print(f"# daq_response  {time.strftime('%Y-%m-%d %H:%M')}")
    print(f"{'rate Hz':>10} {'passband dev dB':>16} {'gain 0.49fs dB':>14} {'alias dB':>9}")
    for rate in (640.0, 12e3, 25.6e3, 48e3, 51.2e3, 102.4e3):
        pb = [20 * math.log10(gain(rate, x * rate)) for x in np.linspace(0.01, 0.45, 12)]
        mid = 20 * math.log10(gain(rate, 0.49 * rate))
        stop = [x for x in (0.55, 0.6, 0.75, 1.0, 1.45, 2.7, 7.3) if x * rate < FIN / 2]
        sb = max(20 * math.log10(gain(rate, x * rate) + 1e-12) for x in stop)
        print(f"{rate:10g} {max(abs(v) for v in pb):16.2e} {mid:14.2f} {sb:9.1f}")


if __name__ == "__main__":
    main()
