"""Geometry of a localized defect: its angular span, the sink of the body rolling over it
and the deepest sink (Eq. 1-3, 23-24 for the outer race; their extension to the inner race
and to a defect on a ball, docs/model.md "Other faults").

A defect of length a_d with edges rounded to r_d lies on a *carrier* surface (a race or a
ball); a *rolling body* (the ball, or a race for a ball defect) passes over it. With theta
the angle, about the carrier's centre, between the rolling body's centre and the centre of
the edge it pivots on, and beta the angle at the edge centre, the sink is

    h(theta) = q (1 - cos beta) + p (1 - cos theta),   sin beta = ratio sin theta,

where (derived from the triangle carrier centre - edge centre - rolling body's centre):

    outer race (Eq. 23-24 as printed): q = R_b + r_d, ratio = (R_o + r_d)/(R_b + r_d), p = 0
        (the exact triangle adds p = -(R_o + r_d); the paper drops it, and so do we);
    inner race (convex):   q = R_b + r_d, ratio = (R_i - r_d)/(R_b + r_d), p = R_i - r_d;
    ball on the inner race: q = R_i + r_d, ratio = (R_b - r_d)/(R_i + r_d), p = R_b - r_d;
    ball on the outer race: q = -(R_o - r_d), ratio = (R_b - r_d)/(R_o - r_d), p = R_b - r_d.

The span theta_d follows from (carrier edge radius) sin(theta_d / 2) = a_d / 2 + r_d and
eta (the half span seen from the rolling body at the deepest point, Eq. 1) from
|q| sin(eta) = a_d / 2 + r_d. Pure Python: the parameters' checks use it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

#: kinds of carrier/rolling-body pairs
OUTER, INNER, BALL_INNER, BALL_OUTER = "outer_race", "inner_race", "ball_inner", "ball_outer"


@dataclass(frozen=True)
class DefectGeometry:
    """Angular extent of a defect and the sink law of the body rolling over it."""

    eta: float          # half span seen from the rolling body at the deepest point, Eq. 1
    theta_d: float      # full angular span about the carrier's centre (assumption 9)
    sink_ratio: float   # ratio of sin beta = ratio sin theta (Eq. 24)
    sink_radius: float  # q of h = q (1 - cos beta) + p (1 - cos theta) (Eq. 23)
    race_term: float    # p (0 for the outer race, as printed)
    max_sink: float     # h at the defect centre


def radii(pitch_diameter: float, ball_diameter: float) -> tuple[float, float, float]:
    """(R_b, R_i, R_o): ball radius and the inner and outer race radii at the ball contact."""
    return (ball_diameter / 2.0, (pitch_diameter - ball_diameter) / 2.0,
            (pitch_diameter + ball_diameter) / 2.0)


def defect_geometry(kind: str, pitch_diameter: float, ball_diameter: float, length: float,
                    edge_radius: float) -> DefectGeometry:
    """The geometry of a defect of ``kind`` (OUTER, INNER, BALL_INNER, BALL_OUTER).
    Raises ValueError if the rolling body would fall into it (Eq. 1 without solution)."""
    rb, ri, ro = radii(pitch_diameter, ball_diameter)
    r = edge_radius
    half = length / 2.0 + r
    if kind == OUTER:
        carrier, q, p = ro + r, rb + r, 0.0
    elif kind == INNER:
        carrier, q, p = ri - r, rb + r, ri - r
    elif kind == BALL_INNER:
        carrier, q, p = rb - r, ri + r, rb - r
    elif kind == BALL_OUTER:
        carrier, q, p = rb - r, -(ro - r), rb - r
    else:
        raise ValueError(kind)
    if not (half < carrier and half < abs(q)):
        raise ValueError("Eq. 1 has no solution: the body would fall into the defect")
    eta = math.asin(half / abs(q))
    theta_d = 2.0 * math.asin(half / carrier)
    ratio = carrier / abs(q)
    if kind == OUTER:  # exactly the expressions of Eq. 1, 23-24 (and of before)
        return DefectGeometry(eta, theta_d, (ro + r) / (rb + r), rb + r,
                              0.0, (rb + r) * (1.0 - math.cos(eta)))
    sb = min(1.0, ratio * math.sin(theta_d / 2.0))
    deepest = q * (1.0 - math.sqrt(1.0 - sb * sb)) + p * (1.0 - math.cos(theta_d / 2.0))
    return DefectGeometry(eta, theta_d, ratio, q, p, deepest)
