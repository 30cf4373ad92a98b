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
from numba import njit

from .base import DIRECT, EXPLICIT, LINEAR_MAP, Formulation

GROUNDED = Formulation(
    name="grounded",
    code=1,
    summary="housing on k_h to the ground, F_r through the shaft, Hertz forces linearised "
            "about Eq. 22 (docs/model.md, load paths)",
    supports=frozenset({LINEAR_MAP, EXPLICIT, DIRECT}),
)


@njit(cache=True)
def coefficients(dyn, x, kb, ce, nlz, s_cos):
    """(x_q, K_b, C_e) from the quasi-static solution."""
    return x, kb, ce


@njit(cache=True)
def rows(xq, kb, ce, fimp, st):
    """a_s = s . y + s0, a_h = h . y + h0 for y = (x_s, v_s, x_h, v_h)."""
    ims, imh = st.inv_ms, st.inv_mh
    s1 = -(st.ks + kb) * ims
    s2 = -(st.cs + ce) * ims
    s3 = kb * ims
    s4 = ce * ims
    s0 = (st.ks * st.x_ref + kb * xq - fimp) * ims
    h1 = kb * imh
    h2 = ce * imh
    h3 = -(st.kh + kb) * imh
    h4 = -(st.ch + ce) * imh
    h0 = (st.fr - kb * xq + fimp) * imh
    return s0, s1, s2, s3, s4, h0, h1, h2, h3, h4


def equilibrium(dyn, c0: float, c1: float) -> tuple[float, float]:
    """(x_s, x_h) at rest: the housing support carries F_r."""
    xh = dyn.fr / dyn.kh
    return c0 + xh, xh


def stiffness(dyn, c1: float) -> np.ndarray:
    return np.array([[dyn.ks + c1, -c1], [-c1, dyn.kh + c1]])
