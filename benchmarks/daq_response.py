"""Measured response and cost of the virtual DAQ's anti-aliasing filter, the multistage
cascade (the default) beside the single stage, on sines (docs/daq.md).

    .venv/bin/python benchmarks/daq_response.py [--rates 12800,51200,102400,2000000]

For each rate and filter: the worst gain deviation over 0..0.45 fs, the gain at 0.49 fs
(transition band), the worst leakage of an input above 0.55 fs (up to the simulator's
Nyquist, 1 MHz), the stages, the multiply-adds per output sample, and the time to filter
one second of 2 MHz input (best of three, one channel; compiled before timing).
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from bearing_sim_ros.daq.resampler import Resampler

FIN = 2e6


def gain(rate: float, f: float, multistage: bool) -> float:
    r = Resampler(FIN, rate, multistage=multistage)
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


def seconds_per_second(rate: float, multistage: bool) -> float:
    """Time to filter 1 s of input, in 20 ms chunks as the node feeds it (best of 3)."""
    x = np.random.default_rng(0).standard_normal(int(FIN))
    chunks = np.split(x, 50)
    Resampler(FIN, rate, multistage=multistage).process(x[:100_000])  # compile
    best = math.inf
    for _ in range(3):
        r = Resampler(FIN, rate, multistage=multistage)
        t0 = time.perf_counter()
        for c in chunks:
            r.process(c)
        best = min(best, time.perf_counter() - t0)
    return best


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rates", default="640,12800,51200,102400,2000000")
    ap.add_argument("--response", default="12800,51200,102400",
                    help="rates whose response is measured (slow at low rates)")
    a = ap.parse_args()
    rates = [float(r) for r in a.rates.split(",")]
    measured = {float(r) for r in a.response.split(",") if r}
    print(f"# daq_response  {time.strftime('%Y-%m-%d %H:%M')}")
    print(f"{'rate Hz':>10} {'filter':>7} {'stages':>12} {'MAC/sample':>10} "
          f"{'s per s':>8} {'passband dB':>12} {'0.49fs dB':>9} {'alias dB':>9}")
    for rate in rates:
        for multistage in (False, True):
            r = Resampler(FIN, rate, multistage=multistage)
            stages = "x".join(str(m) for m in r.factors) + "+frac" if r.factors else (
                "none" if r.identity else "frac")
            cost = seconds_per_second(rate, multistage)
            resp = ""
            if rate in measured and not r.identity:
                pb = [20 * math.log10(gain(rate, x * rate, multistage))
                      for x in np.linspace(0.01, 0.45, 12)]
                mid = 20 * math.log10(gain(rate, 0.49 * rate, multistage))
                stop = [x for x in (0.55, 0.6, 0.75, 1.0, 1.45, 2.7, 7.3) if x * rate < FIN / 2]
                sb = max(20 * math.log10(gain(rate, x * rate, multistage) + 1e-12)
                         for x in stop)
                resp = f"{max(abs(v) for v in pb):12.2e} {mid:9.2f} {sb:9.1f}"
            name = "multi" if multistage else "single"
            print(f"{rate:10g} {name:>7} {stages:>12} {r.taps_per_output:10.0f} "
                  f"{cost:8.4f} {resp}", flush=True)


if __name__ == "__main__":
    main()
