"""The equations of motion, written once, and the one dispatch to a formulation's force law.

Every formulation (``..formulations``) is a linear two-mass system once its coefficients
c0, c1, c2 are known at the cage angle; with y = (x_s, v_s, x_h, v_h):

    m_s a_s = -(k_s + c1) x_s - (c_s + c2) v_s + c1 x_h + c2 v_h + S_s + c1 c0 - rho F_imp + F_sh
    m_h a_h =  c1 x_s + c2 v_s - (k_h + c1) x_h - (c_h + c2) v_h + S_h - c1 c0 + F_imp

c1 is the ball stiffness on the load line, c2 the squeeze-film damping C_e, c0 the
quasi-static approach the ball springs act about (0 for springs through the origin); k_h the
housing's spring to the ground (0 in the rig), S_s and S_h the constant forces of the load
path, rho 1 when F_imp acts between the rings, F_sh the rotor's unbalance and misalignment
force on the shaft (forcing.*, 0 by default). Each formulation's module says what they are
(its load path) and computes c0, c1, c2 from Eq. 22's solution (its force law).
"""

from __future__ import annotations

from numba import njit

from ..formulations import grounded, paper, rig

RIG, GROUNDED, PAPER = rig.RIG.code, grounded.GROUNDED.code, paper.PAPER.code


@njit(cache=True)
def coefficients(dyn, x, kb, ce, nlz, s_cos):
    """The formulation's (c0, c1, c2) from Eq. 22's solution: x_q, K_b, C_e (rig, grounded)
    or 0, the switched springs' K, C_e (paper)."""
    if dyn.formulation == PAPER:
        return paper.coefficients(dyn, x, kb, ce, nlz, s_cos)
    if dyn.formulation == GROUNDED:
        return grounded.coefficients(dyn, x, kb, ce, nlz, s_cos)
    return rig.coefficients(dyn, x, kb, ce, nlz, s_cos)


@njit(cache=True)
def rows(dyn, c0, c1, c2, fimp, fsh):
    """(s0..s4, h0..h4): a_s = s . y + s0, a_h = h . y + h0 for y = (x_s, v_s, x_h, v_h);
    ``fimp`` the impact force, ``fsh`` the rotor's force on the shaft (forcing.*), N.

    The rows depend on the coefficients only, so they are computed off the integrator's
    critical path; the RK4 stages are then short dot products.
    """
    ims, imh = dyn.inv_ms, dyn.inv_mh
    s1 = -(dyn.ks + c1) * ims
    s2 = -(dyn.cs + c2) * ims
    s3 = c1 * ims
    s4 = c2 * ims
    s0 = (dyn.static_s + c1 * c0 - dyn.reaction * fimp + fsh) * ims
    h1 = c1 * imh
    h2 = c2 * imh
    h3 = -(dyn.kh + c1) * imh
    h4 = -(dyn.ch + c2) * imh
    h0 = (dyn.static_h - c1 * c0 + fimp) * imh
    return s0, s1, s2, s3, s4, h0, h1, h2, h3, h4


@njit(cache=True)
def accel(r, xs, vs, xh, vh):
    """(a_s, a_h) of the state from the rows of :func:`rows`."""
    a_s = (r[1] * xs + r[2] * vs) + (r[3] * xh + r[4] * vh) + r[0]
    a_h = (r[6] * xs + r[7] * vs) + (r[8] * xh + r[9] * vh) + r[5]
    return a_s, a_h
