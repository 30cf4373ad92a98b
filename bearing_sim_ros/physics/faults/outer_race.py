"""Localized outer-race defects: geometry (Eq. 1-3), ball sink (Eq. 23-29) and the impact
at the trailing edge (Eq. 4-16); the paper's fault (Table 2, ``defect.*``), and
``defect.count`` of them of one size ``defect.spacing_deg`` apart.

The defect is stationary, so its sink is part of the phase table (kernels/quasi_static.py)
and the fast path covers it. Angles in rad, lengths in m, forces in N, times in s.
"""

from __future__ import annotations

import math

from numba import njit

from ..geometry import OUTER, defect_geometry
from ..kernels.types import MAX_OUTER, OuterRaceConstants, Pulses, Windows
from ..kinematics import Kinematics
from ..output import ImpactEvents
from ..parameters import ball_mass
from ..schedule import CageSchedule
from .base import BallForce, Fault, merge, struck
from .impact import Impact, impact
from .sink import sink_depth

#: the constants of a bearing without this defect
ABSENT = OuterRaceConstants(0, 0.0, (0.0,) * MAX_OUTER, 0.0, (0.0,) * MAX_OUTER, 0.0, 0.0)
#: largest s T of Eq. 29 (beyond it the profile is the same to double precision)
SINK_ST_MAX = 700.0


@njit(cache=True)
def ball_in_defect(c, ang):
    """(inside, h_s) of a ball at angle ``ang`` (rad from the load line): the compiled
    contribution of these defects to the quasi-static solve (kernels/quasi_static.py)."""
    for j in range(c.count):
        rel = (ang - c.entry[j]) % (2.0 * math.pi)
        if rel < c.theta_d:
            return True, sink_depth(rel, c.theta_d, c.sink_st[j], c.sink_ratio,
                                    c.sink_radius, 0.0)
    return False, 0.0


def sink_profile_st(f_co: float, rf: float, theta_d: float, relative_speed: float) -> float:
    """s T of Eq. 29 for a ball of load ``f_co`` crossing ``theta_d`` at ``relative_speed``
    (rad/s): 0 for an unloaded ball; at standstill the profile is its limit, capped."""
    if f_co <= 0.0:
        return 0.0
    t_half = theta_d / 2.0 / relative_speed if relative_speed > 0.0 else math.inf
    return min(math.sqrt(rf) * t_half, SINK_ST_MAX)


class OuterRaceDefect(Fault):
    """The Table 2 defect(s) at ``defect.angle_deg`` (+ k spacing_deg), derived for one
    parameter set."""

    name = "outer_race"
    label = "outer race"

    def __init__(self, params, kin: Kinematics, kn_defect: float, kn_edge: float,
                 ball_force: BallForce, kn_race: float) -> None:
        b, d = params.bearing, params.defect
        r_o = (b.pitch_diameter + b.ball_diameter) / 2.0
        self.centers = [math.radians(d.angle_deg + k * d.spacing_deg) for k in range(d.count)]
        self.center = self.centers[0]
        self.spacing = 2.0 * math.pi / b.n_balls
        self.n_balls = b.n_balls
        self.cage_speed = kin.cage_speed
        self.geometry = defect_geometry(OUTER, b.pitch_diameter, b.ball_diameter, d.length,
                                        d.edge_radius)
        g = self.geometry
        reading = params.contact.impact_load
        self.impacts_at: list[Impact] = []
        #: per defect, the impact of each ball (0-based) when the balls' sizes differ
        #: (bearing.ball_size_spread), else None: every ball strikes alike
        self.by_ball: list[list[Impact] | None] = []
        entries, sts = [], []
        stiffness = (kn_race, kn_defect)  # the 'unloaded' reading's (K_n, K_d)

        def strike(f_co: float) -> Impact:
            return impact(f_co, ball_mass(params), b.ball_diameter / 2.0, r_o,
                          kin.cage_speed * b.pitch_diameter / 2.0, kin.cage_speed, g, kn_edge,
                          reading=reading, stiffness=stiffness)

        self._impact_at, self._ball_force = strike, ball_force
        self._entries = entries

        for alpha in self.centers:
            entry = alpha - g.theta_d / 2.0
            f_co = ball_force(entry)
            imp = strike(f_co)
            self.impacts_at.append(imp)
            self.by_ball.append([strike(ball_force(entry, i)) for i in range(b.n_balls)]
                                if b.ball_size_spread > 0.0 else None)
            entries.append(entry)
            sts.append(sink_profile_st(f_co, imp.rf, g.theta_d, kin.cage_speed))
        self.impact = self.impacts_at[0]
        pad = MAX_OUTER - d.count
        self._constants = OuterRaceConstants(d.count, kn_defect, tuple(entries) + (0.0,) * pad,
                                             g.theta_d, tuple(sts) + (0.0,) * pad,
                                             g.sink_ratio, g.sink_radius)
        # the edge pushes the outer ring along O_B -> O_t: eta ahead of the radius at alpha
        self.edge_angles = [alpha + g.eta for alpha in self.centers]

    @property
    def constants(self) -> OuterRaceConstants:
        return self._constants

    @property
    def crossing_time(self) -> float:
        if self.cage_speed <= 0.0:
            return 0.0
        return self.geometry.theta_d / 2.0 / self.cage_speed

    def events(self, schedule: CageSchedule, n_a: int, n_b: int
               ) -> tuple[ImpactEvents, Pulses, Windows]:
        """Balls reaching a defect centre in steps [n_a, n_b) (Sec. 3, Fig. 8): a ball is
        at the centre when psi = alpha + j phi_s, ball number ((-j) mod Z) + 1. A ball
        that carries no load at the entry does not strike. No windows: the sink is in the
        phase table."""
        parts = []
        varies = self.strike is not None and self.strike.varies
        for alpha, imp, edge, per_ball, entry in zip(self.centers, self.impacts_at,
                                                     self.edge_angles, self.by_ball,
                                                     self._entries):
            proj = self.project(edge)
            if n_b <= n_a or self.cage_speed <= 0:
                continue
            if per_ball is None and not varies and (imp.force <= 0.0
                                                    or imp.contact_force <= 0.0):
                continue
            js, t = schedule.crossings(alpha, self.spacing, n_a, n_b)
            k = len(t)
            if k == 0:
                continue
            ball = (-js) % self.n_balls + 1
            if varies:  # each impact meets the load in force at its time
                loads, turn = self.strike.at(schedule, t)
                impacts = [self._impact_at(self._ball_force(entry - float(a), int(i) - 1,
                                                            float(f)))
                           for i, f, a in zip(ball, loads, turn)]
            elif per_ball is not None:  # each ball strikes with its own load
                impacts = [per_ball[i - 1] for i in ball]
            else:
                impacts = [imp] * k
            part = struck(t, ball, impacts, proj)
            if part is not None:
                parts.append(part)
        events, pulses = merge(parts)
        return events, pulses, Windows.empty()


__all__ = ["ABSENT", "OuterRaceDefect", "SINK_ST_MAX", "ball_in_defect", "sink_profile_st"]
