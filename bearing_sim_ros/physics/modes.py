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


def mean_ball_stiffness(d: DerivedConstants, grid: int = 4096) -> float:
    """The formulation's ball stiffness c1 (N/m) averaged over one ball spacing."""
    table = np.empty((grid + 1, 4))
    build_table(d.bearing, d.dynamics, grid, table)
    return float(np.mean(table[:-1, 1]))


def natural_frequencies(d: DerivedConstants) -> tuple[float, float]:
    """The two natural frequencies (Hz, ascending) of the shaft-housing system."""
    s = d.params.structure
    k = MODULES[d.formulation.name].stiffness(d.dynamics, mean_ball_stiffness(d))
    m_inv_sqrt = np.diag([1.0 / math.sqrt(s.shaft_mass), 1.0 / math.sqrt(s.housing_mass)])
    w2 = np.linalg.eigvalsh(m_inv_sqrt @ k @ m_inv_sqrt)
    f = np.sqrt(np.maximum(w2, 0.0)) / (2.0 * math.pi)
    return float(f[0]), float(f[1])
