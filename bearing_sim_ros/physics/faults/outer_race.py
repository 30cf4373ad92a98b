"""Localized outer-race defect: geometry (Eq. 1-3), ball sink (Eq. 23-29) and the
impact at the trailing edge (Eq. 4-16); the paper's fault (Table 2, ``defect.*``).

Angles in rad, lengths in m, forces in N, times in s.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit
from scipy import optimize

from ..kernels.types import OuterRaceConstants, Pulses
from ..kinematics import Kinematics
from ..output import ImpactEvents
from ..parameters import ball_mass
from ..schedule import CageSchedule
from .base import BallForce, Fault

#: the constants of a bearing without this defect
ABSENT = OuterRaceConstants(0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
#: largest s T of Eq. 29 (beyond it the profile is the same to double precision)
SINK_ST_MAX = 700.0


@dataclass(frozen=True)
class DefectGeometry:
    """Angular extent of the defect and the deepest sink of a ball."""

    eta: float          # eta_s, half span about the ball centre at the deepest point, Eq. 1
    theta_d: float      # full angular span about the bearing centre (assumption 9)
    sink_ratio: float   # (R_o + r_d) / (R_b + r_d) of Eq. 24
    sink_radius: float  # R_b + r_d of Eq. 23
    max_sink: float     # h_s at the defect centre, Eq. 23 with beta = eta


def defect_geometry(ball_diameter: float, outer_race_radius: float, length: float,
                    edge_radius: float) -> DefectGeometry:
    """Eq. 1 (eta_s) and the span theta_d between the edge-curvature centres O_l, O_t.

    theta_d / 2 is chosen so that Eq. 24 gives beta = eta_s at the centre:
    (R_o + r_d) sin(theta_d / 2) = a_d / 2 + r_d.
    """
    rb = ball_diameter / 2.0
    half = length / 2.0 + edge_radius
    eta = math.asin(half / (rb + edge_radius))
    theta_d = 2.0 * math.asin(half / (outer_race_radius + edge_radius))
    return DefectGeometry(eta, theta_d, (outer_race_radius + edge_radius) / (rb + edge_radius),
                          rb + edge_radius, (rb + edge_radius) * (1.0 - math.cos(eta)))


@njit(cache=True)
def sink_depth(rel: float, theta_d: float, s_t: float, sink_ratio: float,
               sink_radius: float) -> float:
    """Ball sink h_s (m) of a ball ``rel`` rad past the defect entry P_s.

    Entry half (0 <= rel < theta_d/2): the ball turns about the leading edge and
    its angle follows Eq. 29, theta = theta_d/2 sinh(s t) / sinh(s T), with
    s = sqrt(rf) (Eq. 27 needs the square root for its units) and T the cage
    time from entry to the centre; ``s_t`` = s T, and the cage time t = T rel /
    (theta_d / 2). s_t <= 0 means the ball carries no load at the entry and does
    not follow the defect (docs/model.md). Exit half: the ball climbs out over
    the trailing edge with the cage, theta = theta_d - rel (mirror of Eq. 24).
    h_s = (1 - cos beta)(R_b + r_d), sin beta = (R_o + r_d)/(R_b + r_d) sin theta
    (Eq. 23-24).
    """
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
    sb = sink_ratio * math.sin(theta)
    if sb >= 1.0:
        sb = 1.0
    return sink_radius * (1.0 - math.sqrt(1.0 - sb * sb))


@njit(cache=True)
def ball_in_defect(c, ang):
    """(inside, h_s) of a ball at angle ``ang`` (rad from the load line): the compiled
    contribution of this fault to the quasi-static solve (kernels/quasi_static.py)."""
    rel = (ang - c.entry) % (2.0 * math.pi)
    if rel < c.theta_d:
        return True, sink_depth(rel, c.theta_d, c.sink_st, c.sink_ratio, c.sink_radius)
    return False, 0.0


@dataclass(frozen=True)
class Impact:
    """The ball striking the trailing edge (Eq. 9-16) and the force pulse it gives."""

    contact_force: float     # F_co, the ball's load on the leading edge (N)
    rf: float                # F_co R_o / J, Eq. 5 (1/s^2)
    omega_f: float           # angular velocity about the leading edge at impact, Eq. 9
    velocity: float          # striking velocity v_0 along the impact line, Eq. 12 (m/s)
    x_cmax: float            # maximum compression, Eq. 16 (m)
    force: float             # F_imp = K_edge x_cmax^1.5 (N)
    duration: float          # length of the force pulse: twice the compression time (s)


def impact(contact_force: float, ball_mass: float, ball_radius: float, outer_race_radius: float,
           pitch_diameter: float, cage_speed: float, omega_b: float,
           geometry: DefectGeometry, edge_constant: float) -> Impact:
    """Impact kinematics and force of a ball arriving at the defect centre.

    Eq. 9: omega_f^2 = omega_b^2 + rf (theta_d/2)^2, rf = F_co R_o / J, J = 2/5 m_b R_b^2;
    omega_b = d theta / dt outside the defect, theta about the bearing centre as Eq. 4-8
    define it, i.e. the cage speed omega_c (docs/model.md).
    Eq. 12-14: v_0 = v_net cos(theta_net + pi/2 - 2 eta), v_1 = omega_f R_b,
    v_2 = omega_c D_p / 2. Eq. 16: 0 = v_0^2 + A x - B x^2.5 with
    A = 10 F_co cos(eta) / (7 m_b), B = 4 k_c / (7 m_b); F_imp = k_c x_cmax^1.5.
    The compression time is t_c = int_0^x_cmax dx / xdot(x) from Eq. 15.
    """
    eta = geometry.eta
    j = 0.4 * ball_mass * ball_radius ** 2
    rf = contact_force * outer_race_radius / j
    omega_f = math.sqrt(omega_b ** 2 + rf * (geometry.theta_d / 2.0) ** 2)
    v1 = omega_f * ball_radius
    v2 = cage_speed * pitch_diameter / 2.0
    v_net = math.sqrt(v1 * v1 + v2 * v2 + 2.0 * v1 * v2 * math.cos(eta))
    theta_net = math.atan2(v2 * math.sin(eta), v1 + v2 * math.cos(eta))
    v0 = v_net * math.cos(theta_net + math.pi / 2.0 - 2.0 * eta)
    if v0 <= 0.0:
        return Impact(contact_force, rf, omega_f, v0, 0.0, 0.0, 0.0)
    a = 10.0 * contact_force * math.cos(eta) / (7.0 * ball_mass)
    b = 4.0 * edge_constant / (7.0 * ball_mass)

    def g(x: float) -> float:
        return v0 * v0 + a * x - b * x ** 2.5

    hi = max((v0 * v0 / b) ** 0.4, (a / b) ** (1 / 1.5)) * 2.0 + 1e-12
    while g(hi) > 0.0:
        hi *= 2.0
    x_max = optimize.brentq(g, 0.0, hi, xtol=1e-18, rtol=1e-14)
    # t_c with x = x_max (1 - u^2): dx = 2 x_max u du, and g ~ u^2 near u = 0
    nodes, weights = np.polynomial.legendre.leggauss(48)
    u = 0.5 * (nodes + 1.0)
    x = x_max * (1.0 - u * u)
    gv = np.maximum(v0 * v0 + a * x - b * x ** 2.5, 0.0)
    integrand = np.where(u > 0, 2.0 * x_max * u / np.sqrt(np.where(gv > 0, gv, 1.0)), 0.0)
    t_c = 0.5 * float(np.sum(weights * integrand))
    force = edge_constant * x_max ** 1.5
    return Impact(contact_force, rf, omega_f, v0, x_max, force, 2.0 * t_c)


class OuterRaceDefect(Fault):
    """The Table 2 defect at ``defect.angle_deg``, derived for one parameter set."""

    name = "outer_race"

    def __init__(self, params, kin: Kinematics, kn_defect: float, kn_edge: float,
                 ball_force: BallForce) -> None:
        b, d = params.bearing, params.defect
        r_o = (b.pitch_diameter + b.ball_diameter) / 2.0
        alpha = math.radians(d.angle_deg)
        self.center = alpha
        self.spacing = 2.0 * math.pi / b.n_balls
        self.n_balls = b.n_balls
        self.cage_speed = kin.cage_speed
        self.geometry = defect_geometry(b.ball_diameter, r_o, d.length, d.edge_radius)
        entry = alpha - self.geometry.theta_d / 2.0
        f_co = ball_force(entry)
        self.impact = impact(f_co, ball_mass(params), b.ball_diameter / 2.0, r_o,
                             b.pitch_diameter, kin.cage_speed, kin.cage_speed, self.geometry,
                             kn_edge)
        # Eq. 29 over the cage time from entry to centre; at standstill the ball does not
        # move: the profile is its limit (no sink before the centre), capped to stay finite
        t_half = (self.geometry.theta_d / 2.0 / kin.cage_speed if kin.cage_speed > 0.0
                  else math.inf)
        s_t = min(math.sqrt(self.impact.rf) * t_half, SINK_ST_MAX) if f_co > 0.0 else 0.0
        self._constants = OuterRaceConstants(1, kn_defect, entry, self.geometry.theta_d, s_t,
                                             self.geometry.sink_ratio,
                                             self.geometry.sink_radius)
        # the edge pushes the outer ring along O_B -> O_t: eta ahead of the radius at alpha
        self.projection = math.cos(alpha + self.geometry.eta)

    @property
    def constants(self) -> OuterRaceConstants:
        return self._constants

    @property
    def crossing_time(self) -> float:
        if self.cage_speed <= 0.0:
            return 0.0
        return self.geometry.theta_d / 2.0 / self.cage_speed

    def impacts(self, schedule: CageSchedule, n_a: int, n_b: int
                ) -> tuple[ImpactEvents, Pulses]:
        """Balls reaching the defect centre in steps [n_a, n_b) (Sec. 3, Fig. 8): a ball is
        at the centre when psi = alpha + j phi_s, ball number ((-j) mod Z) + 1. A ball
        that carries no load at the entry does not strike."""
        imp = self.impact
        if imp.force <= 0.0 or imp.contact_force <= 0.0 or n_b <= n_a or self.cage_speed <= 0:
            return ImpactEvents.empty(), Pulses.empty()
        js, t = schedule.crossings(self.center, self.spacing, n_a, n_b)
        k = len(t)
        if k == 0:
            return ImpactEvents.empty(), Pulses.empty()
        ball = (-js) % self.n_balls + 1
        events = ImpactEvents(t, ball.astype(np.int64), np.full(k, imp.force),
                              np.full(k, imp.x_cmax), np.full(k, imp.velocity),
                              np.full(k, imp.duration))
        return events, Pulses(t, np.full(k, imp.duration), np.full(k, imp.force * self.projection))
