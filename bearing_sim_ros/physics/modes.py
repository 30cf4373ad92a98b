"""Natural frequencies of the linearised structure: where the simulated ringing sits.

The formulation's stiffness matrix on (x_s, x_h) with its ball stiffness averaged over one
ball spacing (the varying compliance moves it by a few per cent), and the masses m_s, m_h.
Undamped: the damping of Table 1 and of the film shifts them by well under 1 %.
"""

from __future__ import annotations

import math

import numpy as np

from .derived import DerivedConstants
from .formulations import MODULES
from .kernels.quasi_static import build_table


def mean_coefficients(d: DerivedConstants, grid: int = 4096) -> tuple[float, float]:
    """The formulation's ball stiffness c1 (N/m) and squeeze damping c2 (N s/m) averaged
    over one ball spacing."""
    table = np.empty((grid + 1, 4))
    build_table(d.bearing, d.dynamics, grid, table, 0, grid + 1)
    return float(np.mean(table[:-1, 1])), float(np.mean(table[:-1, 2]))


def mean_ball_stiffness(d: DerivedConstants, grid: int = 4096) -> float:
    """The formulation's ball stiffness c1 (N/m) averaged over one ball spacing."""
    return mean_coefficients(d, grid)[0]


def housing_response(d: DerivedConstants, f_hz: float) -> float:
    """|a_h / F| (1/kg): the housing acceleration per newton of a sinusoidal force on the
    shaft at f_hz (forcing.*), from the equations of kernels/equations.py with the mean
    coefficients (the varying compliance modulates them by a few per cent)."""
    c1, c2 = mean_coefficients(d)
    dyn = d.dynamics
    w = 2.0 * math.pi * f_hz
    m = np.array([[-w * w / dyn.inv_ms + 1j * w * (dyn.cs + c2) + dyn.ks + c1,
                   -(c1 + 1j * w * c2)],
                  [-(c1 + 1j * w * c2),
                   -w * w / dyn.inv_mh + 1j * w * (dyn.ch + c2) + dyn.kh + c1]])
    x = np.linalg.solve(m, np.array([1.0, 0.0]))
    return float(abs(w * w * x[1]))


def natural_frequencies(d: DerivedConstants) -> tuple[float, float]:
    """The two natural frequencies (Hz, ascending) of the shaft-housing system."""
    s = d.params.structure
    k = MODULES[d.formulation.name].stiffness(d.dynamics, mean_ball_stiffness(d))
    m_inv_sqrt = np.diag([1.0 / math.sqrt(s.shaft_mass), 1.0 / math.sqrt(s.housing_mass)])
    w2 = np.linalg.eigvalsh(m_inv_sqrt @ k @ m_inv_sqrt)
    f = np.sqrt(np.maximum(w2, 0.0)) / (2.0 * math.pi)
    return float(f[0]), float(f[1])
