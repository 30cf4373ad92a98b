"""A grounded housing (most machines): the housing sits on k_h (Table 1) on the frame, the
radial load F_r comes through the shaft, the ball forces are the Hertz forces of Eq. 22
linearised about the quasi-static solution (as in the rig).

With x = x_s - x_h, coefficients (x_q, K_b, C_e) as in the rig, and x_ref the shaft
position at which its support carries no force (x_q(0) + F_r / k_h, so that the bearing
carries F_r at rest, as Eq. 22 says):

    f       = F_r + K_b (x - x_q)
    m_s a_s = -c_s v_s - C_e (v_s - v_h) - k_s (x_s - x_ref) + F_r - f - F_imp
    m_h a_h = -c_h v_h - k_h x_h + C_e (v_s - v_h) + f + F_imp

F_imp acts between the rings (internal, as in the rig).
"""

from __future__ import annotations

import numpy as np

from .base import DIRECT, EXPLICIT, LINEAR_MAP, Formulation
from .rig import coefficients  # noqa: F401 - the same force law: Hertz linearised about Eq. 22

GROUNDED = Formulation(
    name="grounded",
    code=1,
    summary="housing on k_h to the ground, F_r through the shaft, Hertz forces linearised "
            "about Eq. 22 (docs/model.md, load paths)",
    supports=frozenset({LINEAR_MAP, EXPLICIT, DIRECT}),
)


def load_path(fr: float, ks: float, kh: float, x_q0: float) -> tuple[float, float, float, float]:
    """(k_h, S_s, S_h, rho): the housing on k_h; the shaft's support spring about
    x_ref = x_q(0) + F_r / k_h (S_s = k_s x_ref); F_r reaches the housing through the balls
    (S_h = F_r from f); F_imp between the rings."""
    return kh, ks * (x_q0 + fr / kh), fr, 1.0


def equilibrium(dyn, c0: float, c1: float, force: float = 0.0) -> tuple[float, float]:
    """(x_s, x_h) at rest: the housing support carries F_r. (``force``,
    the shaft force a load may follow, is the rig's: no load follows it here)."""
    xh = dyn.fr / dyn.kh
    return c0 + xh, xh  # x_s = x_ref


def stiffness(dyn, c1: float) -> np.ndarray:
    return np.array([[dyn.ks + c1, -c1], [-c1, dyn.kh + c1]])
