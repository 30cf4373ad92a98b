"""Localized inner-race defects (``inner_defect.*``): they turn with the shaft, so each one
meets a ball at BPFI, wherever the ball is; the load it meets follows the load zone once per
revolution (BPFI with sidebands at the shaft frequency in the envelope spectrum: McFadden &
Smith, J. Sound Vib. 96 (1984) 69-82).

The sink and the trailing-edge impact are the paper's Eq. 4-16 and 23-29 on the inner race:
its convex curvature (physics/geometry.py: the sink gains (R_i - r_d)(1 - cos theta)), its
radius R_i in Eq. 5 (rf = F_co R_i / J) and the ball's velocity relative to the turning race,
(omega_s - omega_c) D_p / 2, in Eq. 12-14 (docs/model.md "Inner race").
"""

from __future__ import annotations

import math

import numpy as np

from ..geometry import INNER, defect_geometry, radii
from ..kinematics import Kinematics
from ..parameters import ball_mass
from .base import BallForce
from .impact import Impact, impact
from .moving import MovingDefect, Track


class InnerRaceDefect(MovingDefect):
    """``inner_defect.count`` defects on the inner race, derived for one parameter set."""

    name = "inner_race"
    label = "inner race"

    def __init__(self, params, kin: Kinematics, kn_defect: float, kn_edge: float,
                 ball_force: BallForce, kn_race: float) -> None:
        b, d = params.bearing, params.inner_defect
        self.geometry = defect_geometry(INNER, b.pitch_diameter, b.ball_diameter, d.length,
                                        d.edge_radius)
        self.ball_radius, self.race_radius, _ = radii(b.pitch_diameter, b.ball_diameter)
        self.pitch_diameter = b.pitch_diameter
        self.mass = ball_mass(params)
        self.kn_edge = kn_edge
        self.stiffness = (kn_race, kn_defect)  # the 'unloaded' reading's (K_n, K_d)
        self.reading = params.contact.impact_load
        self.relative_speed = 2.0 * math.pi * kin.shaft_hz - kin.cage_speed
        # the defect at alpha on the shaft is at ball i when psi + i phi_s = theta + alpha:
        # theta - psi = -alpha + j phi_s with i = j mod Z
        spacing = 2.0 * math.pi / b.n_balls
        tracks = [Track(-math.radians(d.angle_deg + k * d.spacing_deg), spacing, -1.0, 1.0,
                        (self.geometry,), (kn_defect,)) for k in range(d.count)]
        super().__init__(b.n_balls, ball_force, tracks)

    @property
    def crossing_time(self) -> float:
        if self.relative_speed <= 0.0:
            return 0.0
        return self.geometry.theta_d / 2.0 / self.relative_speed

    def ball_of(self, j: np.ndarray) -> np.ndarray:
        return np.mod(j, self.n_balls)

    def meeting(self, j: int, f_co: float, rate: float) -> Impact:
        return impact(f_co, self.mass, self.ball_radius, self.race_radius,
                      rate * self.pitch_diameter / 2.0, rate, self.geometry, self.kn_edge,
                      reading=self.reading, stiffness=self.stiffness)

    def projection(self, j: int, ball_angle: float) -> float:
        # the race moves past the ball: the trailing edge is behind it, eta before its radius
        return self.project(ball_angle - self.geometry.eta)


__all__ = ["InnerRaceDefect"]
