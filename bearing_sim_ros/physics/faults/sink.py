"""The compiled sink of a ball into a defect (or of a race into a ball's defect), in time.

Entry half: the rolling body turns about the leading edge and its angle follows Eq. 29,
theta = theta_d/2 sinh(s t) / sinh(s T), s = sqrt(rf) (Eq. 27 needs the square root for its
units), T the time from entry to centre, ``s_t`` = s T; s_t <= 0 means the body carries no
load at the entry and does not follow the defect (docs/model.md). Exit half: it climbs out
over the trailing edge, theta = theta_d - rel (mirror of Eq. 24). The depth is
h = q (1 - cos beta) + p (1 - cos theta), sin beta = ratio sin theta (physics/geometry.py;
p = 0 for the outer race, Eq. 23-24 as printed).
"""

from __future__ import annotations

import math

from numba import njit


@njit(cache=True)
def sink_depth(rel, theta_d, s_t, ratio, q, p):
    """Sink h (m) of a body ``rel`` rad past the defect entry (angle about the carrier)."""
    half = 0.5 * theta_d
    if rel < 0.0 or rel >= theta_d or s_t <= 0.0:
        return 0.0
    if rel < half:
        u = rel / half  # t / T
        # sinh(s_t u) / sinh(s_t), written to stay finite for large s_t
        num = math.exp(s_t * (u - 1.0)) * (1.0 - math.exp(-2.0 * s_t * u))
        den = 1.0 - math.exp(-2.0 * s_t)
        theta = half * num / den
    else:
        theta = theta_d - rel
    sb = ratio * math.sin(theta)
    if sb >= 1.0:
        sb = 1.0
    h = q * (1.0 - math.sqrt(1.0 - sb * sb))
    if p != 0.0:
        h += p * (1.0 - math.cos(theta))
    return h
