"""Quasi-static load distribution (Eq. 20-22) at a cage angle, for analysis and tests.

The compiled solver lives in :mod:`.kernels.quasi_static`; this module wraps it with numpy
arrays and finds where the number of loaded balls changes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import optimize

from .derived import DerivedConstants
from .kernels.quasi_static import ball_loads


@dataclass(frozen=True)
class LoadDistribution:
    """Eq. 22 solved at one cage angle."""

    psi: float              # cage angle (rad)
    approach: float         # relative approach x of the rings (m)
    forces: np.ndarray      # contact force of every ball (N), ball 1 first
    stiffness: np.ndarray   # tangent contact stiffness, Eq. 19 (N/m)
    angles: np.ndarray      # ball angles from the load line (rad)
    half_angle: float       # load-zone half angle psi_LZ = acos(o / x) (rad)

    @property
    def n_lz(self) -> int:
        return int(np.count_nonzero(self.forces > 0.0))

    @property
    def load_line_sum(self) -> float:
        """sum F_i cos psi_i, which Eq. 22 sets equal to F_r (N)."""
        return float(np.sum(self.forces * np.cos(self.angles)))


def distribute(derived: DerivedConstants, psi: float) -> LoadDistribution:
    """Solve Eq. 22 at cage angle ``psi`` (defect included if the parameters have one)."""
    k = derived.bearing
    n = k.n_balls
    forces = np.zeros(n)
    x = ball_loads(psi, k, np.empty(n), np.empty(n), np.empty(n), forces)
    kn = np.full(n, k.kn)
    stiff = np.where(forces > 0, 1.5 * kn ** (2 / 3) * np.maximum(forces, 0) ** (1 / 3), 0.0)
    o = k.outer
    if o.count:
        ang = psi + np.arange(n) * k.spacing
        inside = np.zeros(n, dtype=bool)
        for entry in o.entry[:o.count]:
            inside |= (ang - entry) % (2 * math.pi) < o.theta_d
        stiff = np.where(inside & (forces > 0),
                         1.5 * o.kn ** (2 / 3) * np.maximum(forces, 0) ** (1 / 3), stiff)
    angles = psi + np.arange(n) * k.spacing
    angles = (angles + math.pi) % (2 * math.pi) - math.pi
    return LoadDistribution(psi, float(x), forces, stiff, angles,
                            math.acos(min(1.0, k.offset / x)))


def n_lz_switches(derived: DerivedConstants, samples: int = 2000
                  ) -> list[tuple[float, int, int]]:
    """Cage angles in [0, phi_s) where N_LZ changes: (angle, before, after).

    Scans ``samples`` angles, then refines each change by bisection to 1e-12 rad.
    """
    phi = derived.spacing
    grid = np.linspace(0.0, phi, samples + 1)
    counts = [distribute(derived, p).n_lz for p in grid]
    out = []
    for i in range(samples):
        if counts[i] != counts[i + 1]:
            a, b = grid[i], grid[i + 1]
            ca = counts[i]
            while b - a > 1e-12:
                m = 0.5 * (a + b)
                if distribute(derived, m).n_lz == ca:
                    a = m
                else:
                    b = m
            out.append((0.5 * (a + b), counts[i], counts[i + 1]))
    return out


def fit_load_deflection_constant(derived_for, target_angle: float, bracket=(1e9, 1e13)) -> float:
    """K_n for which the first N_LZ switch of ``derived_for(kn)`` is at ``target_angle``."""
    def err(log_kn: float) -> float:
        sw = n_lz_switches(derived_for(math.exp(log_kn)), samples=400)
        return sw[0][0] - target_angle if sw else -target_angle
    return math.exp(optimize.brentq(err, math.log(bracket[0]), math.log(bracket[1]),
                                    xtol=1e-10))
