"""The equations of motion of every formulation behind one compiled dispatch.

``dyn.formulation`` is the code of a :mod:`..formulations` record; each branch calls that
formulation's own compiled functions, so the equations are written once, in its module.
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
def rows(dyn, c0, c1, c2, fimp):
    """(s0..s4, h0..h4): a_s = s . y + s0, a_h = h . y + h0 for y = (x_s, v_s, x_h, v_h)."""
    if dyn.formulation == PAPER:
        return paper.rows(c0, c1, c2, fimp, dyn)
    if dyn.formulation == GROUNDED:
        return grounded.rows(c0, c1, c2, fimp, dyn)
    return rig.rows(c0, c1, c2, fimp, dyn)


@njit(cache=True)
def accel(r, xs, vs, xh, vh):
    """(a_s, a_h) of the state from the rows of :func:`rows`."""
    a_s = (r[1] * xs + r[2] * vs) + (r[3] * xh + r[4] * vh) + r[0]
    a_h = (r[6] * xs + r[7] * vs) + (r[8] * xh + r[9] * vh) + r[5]
    return a_s, a_h
