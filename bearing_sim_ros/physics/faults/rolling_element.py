"""A localized defect on one ball (``ball_defect.*``): it spins with the ball and strikes
the outer and the inner race in turn, once each per spin revolution: 2 x BSF, modulated by
the ball's way through the load zone once per cage revolution (sidebands at FTF: Randall &
Antoni, MSSP 25 (2011) 485-520, Sec. 2.1; Sawalhi & Randall, MSSP 22 (2008) 1924-1951).

The defect is the carrier of the sink law (physics/geometry.py): the race rolls over the
ball's defect, so the race surface sinks into it by q (1 - cos beta) + p (1 - cos theta)
with the ball's radius as the carrier and the race's (convex inner, concave outer) as the
rolling body. The spin angle relative to the cage is phi = phi_0 + psi (D_p + d) / d (pure
rolling on the outer race: BSF / FTF = (D_p + d) / d). In Eq. 5-16 the pivot radius is R_b
and the relative speed the surface speed of the spin, omega_R R_b (docs/model.md "Ball").
"""

from __future__ import annotations

import math

import numpy as np

from ..geometry import BALL_INNER, BALL_OUTER, defect_geometry, radii
from ..kinematics import Kinematics
from ..parameters import ball_mass
from .base import BallForce
from .impact import Impact, impact
from .moving import MovingDefect, Track


class BallDefect(MovingDefect):
    """The defect on ball ``ball_defect.ball``, derived for one parameter set."""

    name = "rolling_element"
    label = "rolling element"

    def __init__(self, params, kin: Kinematics, kn: float, kn_edges: tuple[float, float],
                 ball_force: BallForce) -> None:
        b, d = params.bearing, params.ball_defect
        args = (b.pitch_diameter, b.ball_diameter, d.length, d.edge_radius)
        # meeting j: even on the outer race (phi = 2 pi k), odd on the inner (phi = pi + ...)
        self.geometries = (defect_geometry(BALL_OUTER, *args), defect_geometry(BALL_INNER, *args))
        self.ball_radius = radii(b.pitch_diameter, b.ball_diameter)[0]
        self.mass = ball_mass(params)
        self.kn_edges = kn_edges
        self.ratio = (b.pitch_diameter + b.ball_diameter) / b.ball_diameter
        self.spin_speed = self.ratio * kin.cage_speed
        self.ball = d.ball - 1
        track = Track(-math.radians(d.angle_deg), math.pi, self.ratio, 0.0, self.geometries,
                      (kn, kn))
        super().__init__(b.n_balls, ball_force, [track])

    @property
    def crossing_time(self) -> float:
        if self.spin_speed <= 0.0:
            return 0.0
        return max(g.theta_d for g in self.geometries) / 2.0 / self.spin_speed

    def ball_of(self, j: np.ndarray) -> np.ndarray:
        return np.full(j.shape, self.ball, dtype=np.int64)

    def meeting(self, j: int, f_co: float, rate: float) -> Impact:
        g = self.geometries[j % 2]
        return impact(f_co, self.mass, self.ball_radius, self.ball_radius,
                      rate * self.ball_radius, rate, g, self.kn_edges[j % 2])

    def projection(self, j: int, ball_angle: float) -> float:
        return self.project(ball_angle)


__all__ = ["BallDefect"]
