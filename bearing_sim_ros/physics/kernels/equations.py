"""The equations of motion of every formulation behind one compiled dispatch.

``dyn.formulation`` is the code of a :mod:`..formulations` record; each branch calls that
formulation's own compiled functions, so the equations are written once, in its module.
"""

from __future__ import annotations

from numba import njit

from ..formulations import rig


@njit(cache=True)
def rows(dyn, xq, kb, ce, fimp):
    """(s0..s4, h0..h4): a_s = s . y + s0, a_h = h . y + h0 for y = (x_s, v_s, x_h, v_h)."""
    return rig.rows(xq, kb, ce, fimp, dyn)


@njit(cache=True)
def accel(r, xs, vs, xh, vh):
    """(a_s, a_h) of the state from the rows of :func:`rows`."""
    a_s = (r[1] * xs + r[2] * vs) + (r[3] * xh + r[4] * vh) + r[0]
    a_h = (r[6] * xs + r[7] * vs) + (r[8] * xh + r[9] * vh) + r[5]
    return a_s, a_h
