"""The CWRU rig's path measured from the fault's own harmonics: which modes ring in the
resonance band, and how damped each is (issue 26, item 1: the path a shared block must have),
real beside simulated.

    .venv/bin/python benchmarks/cwru_modes.py [--sim] [--seconds 10] [--set NAME=VALUE ...]

A faulty bearing strikes once per fault period, so its spectrum in the resonance band is a
comb of lines at k times the fault frequency whose heights trace the path's response: for
short pulses (0.1-0.3 ms here, smooth over a few kHz) the comb's envelope is |H(f)|^2. For
each of the thirteen faulty records of offline.cwru.RECORDS (and with ``--sim`` its
scenario): a Welch spectrum of 1 Hz bins, the power within +-(0.3 % + 2 Hz) of each
harmonic in 2-4.5 kHz (slip smears the high harmonics), and a least-squares fit of the
logarithm of those powers by one base-excited mode and by two, the form of
daq/transmission.py,

    |sum_m a_m s^2 / (s^2 + 2 zeta_m w_m s + w_m^2)|^2,   s = 2 pi i f,

(a_m real: two modes may add or cancel between their frequencies). Printed: each fit's
modes (frequency, damping ratio), the second mode's amplitude over the first's, and the
rms residual of the fit in dB.

Why a fit and not the ring's decay. Two modes a few hundred Hz apart beat: their summed
envelope falls to 1/e within half a beat period however lightly each is damped, so the
decay of the median ring (cwru_events.py --decay) reads one heavily damped mode where there
are two lightly damped ones. tests/offline/test_cwru_path.py checks both on a signal whose
modes are known. docs/validation.md, "The path's modes, measured on the comb", records a run.
"""

from __future__ import annotations

import os
import sys

import numpy as np
from scipy import optimize

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cwru_events import record_arguments, record_signals  # noqa: E402
from cwru_floor import spectrum  # noqa: E402

#: the resonance band the comb is read in (Hz)
BAND = (2000.0, 4500.0)
#: frequencies (Hz) the two-mode fit starts from, each pair both ways round in sign
STARTS = ((3400.0, 2850.0), (3300.0, 2650.0), (3600.0, 3000.0))


def comb(x: np.ndarray, rate: float, fault_hz: float, band=BAND
         ) -> tuple[np.ndarray, np.ndarray]:
    """(frequencies, powers) of the harmonics of ``fault_hz`` in ``band``: each the power of
    a 1 Hz Welch spectrum within +-(0.3 % + 2 Hz) of k fault_hz."""
    f, p = spectrum(np.asarray(x, np.float64), rate, 1.0)
    ks = np.arange(int(np.ceil(band[0] / fault_hz)), int(band[1] / fault_hz) + 1)
    hz = ks * fault_hz
    power = np.array([p[np.abs(f - h) <= 0.003 * h + 2.0].sum() for h in hz])
    return hz, power


def response(theta: np.ndarray, f: np.ndarray) -> np.ndarray:
    """|sum_m a_m R_m(f)|^2 for theta = (f_1, zeta_1, a_1, f_2, zeta_2, a_2, ...)."""
    s = 2j * np.pi * f
    h = np.zeros(f.shape, dtype=complex)
    for fn, zeta, a in np.reshape(theta, (-1, 3)):
        w = 2 * np.pi * fn
        h += a * s * s / (s * s + 2 * zeta * w * s + w * w)
    return np.abs(h) ** 2


def fit(hz: np.ndarray, power: np.ndarray, modes: int) -> tuple[np.ndarray, float]:
    """The least-squares fit of log(power) by ``modes`` (1 or 2) modes: (theta sorted by
    amplitude, the first the strongest; the rms residual in dB)."""
    y = np.log(power)
    scale = float(np.sqrt(power.max()) * 0.05)
    if modes == 1:
        starts = [[hz[int(np.argmax(power))], 0.03, scale]]
    else:
        starts = [[f1, 0.03, scale, f2, 0.03, sign * scale]
                  for f1, f2 in STARTS for sign in (1.0, -1.0)]
    lo = [BAND[0] * 0.8, 1e-3, -np.inf] * modes
    hi = [BAND[1] * 1.2, 0.5, np.inf] * modes
    best = None
    for th0 in starts:
        r = optimize.least_squares(lambda th: np.log(response(th, hz) + 1e-300) - y,
                                   np.array(th0, dtype=np.float64), bounds=(lo, hi),
                                   x_scale="jac")
        if best is None or r.cost < best.cost:
            best = r
    theta = np.reshape(best.x, (-1, 3))
    theta = theta[np.argsort(-np.abs(theta[:, 2]))]
    rms_db = float(10.0 / np.log(10.0) * np.sqrt(np.mean(best.fun ** 2)))
    return theta.ravel(), rms_db


def describe(theta: np.ndarray, rms_db: float) -> str:
    m = np.reshape(theta, (-1, 3))
    text = "  ".join(f"{fn:5.0f} Hz {zeta:.3f}" for fn, zeta, _ in m)
    if len(m) > 1:
        text += f"  a2/a1 {m[1, 2] / m[0, 2]:+.2f}"
    return f"{text}  ({rms_db:.1f} dB)"


def main() -> None:
    ap = record_arguments(__doc__, 10.0)
    a = ap.parse_args()
    print(f"{'record':24s} {'one mode: Hz, zeta':>28s}    two modes: Hz, zeta; a2/a1 "
          "(rms residual)")
    for case, _, _, _, fault_hz, rows in record_signals(a):
        for label, x in rows:
            hz, power = comb(x, case.rate, fault_hz)
            one, two = fit(hz, power, 1), fit(hz, power, 2)
            print(f"{case.name + ' ' + label:24s} {describe(*one):>28s}    {describe(*two)}",
                  flush=True)


if __name__ == "__main__":
    main()
