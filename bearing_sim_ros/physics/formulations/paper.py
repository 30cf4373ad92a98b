"""Eq. 30 as printed (paper replication, not physical): every ball in the load zone a linear
spring of fixed stiffness through the origin, switched on and off with mu_i; the housing on
k_h, the shaft on k_s, F_r and F_imp on the housing.

    m_s a_s + (c_s + c_e) v_s - c_e v_h + k_s x_s + K (x_s - x_h) = 0
    m_h a_h - c_e v_s + (c_e + c_h) v_h + k_h x_h - K (x_s - x_h) = F_imp - F_r

with K = sum mu_i k_i cos psi_i and k_i = 3/2 K_n^(2/3) (F_r / N_LZ)^(1/3), the Eq. 19
stiffness of a ball carrying an equal share of the load (the paper does not say which
K_ni it used; this is the reading that reproduces Figs. 12-13, docs/model.md). What is not
physical: the springs do not exert the Hertz force (a spring through the origin gives
K x, not K_n delta^1.5 and the clearance), K jumps when a ball enters or leaves, and with
k_h far stiffer than the balls almost all of F_r goes to the ground instead of through the
balls that Eq. 22 loads with it. The coefficients are (unused, K, C_e).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .base import DIRECT, EXPLICIT, LINEAR_MAP, Formulation

PAPER = Formulation(
    name="paper",
    code=2,
    summary="Eq. 30 as printed: switched linear ball springs, housing on k_h, F_r and F_imp "
            "on the housing (paper replication, not physical)",
    supports=frozenset({LINEAR_MAP, EXPLICIT, DIRECT}),
    paper_replication=True,
)


@njit(cache=True)
def coefficients(dyn, x, kb, ce, nlz, s_cos):
    """(0, K = sum mu_i k_i cos psi_i, C_e): the switched springs of the loaded balls."""
    if nlz <= 0:
        return 0.0, 0.0, ce
    return 0.0, dyn.k_ball * (dyn.fr / nlz) ** (1.0 / 3.0) * s_cos, ce


def load_path(fr: float, ks: float, kh: float, x_q0: float) -> tuple[float, float, float, float]:
    """(k_h, S_s, S_h, rho): springs through the origin (c0 = 0, no constant on the shaft),
    F_r on the housing (S_h = -F_r), F_imp on the housing alone."""
    return kh, 0.0, -fr, 0.0


def stiffness(dyn, c1: float) -> np.ndarray:
    return np.array([[dyn.ks + c1, -c1], [-c1, dyn.kh + c1]])


def equilibrium(dyn, c0: float, c1: float, force: float = 0.0) -> tuple[float, float]:
    """(x_s, x_h) at rest: the static solve of the two springs' system under F_r. (``force``,
    the shaft force a load may follow, is the rig's: no load follows it here)."""
    xs, xh = np.linalg.solve(stiffness(dyn, c1), np.array([0.0, -dyn.fr]))
    return float(xs), float(xh)
