"""What the moving defects share: a defect on the inner race (it turns with the shaft) or on
a ball (it turns with the ball's spin) meets the loaded balls at times the schedule gives,
and holds a ball for a short window around each meeting.

Each meeting is one crossing of ``angle + j spacing`` by L = cage psi + shaft theta
(physics/schedule.py): the defect centre is at the ball. The window is the time the ball
(or race) needs to cross the defect's span at L's rate; inside it the kernels solve Eq. 22
directly with the defect's sink on that ball (kernels/quasi_static.py). The load on the ball
at the meeting (the healthy bearing's distribution, Eq. 22) sets the sink's time profile
(Eq. 29) and the impact (Eq. 4-16): outside the load zone the ball carries nothing and
neither sinks nor strikes, which is the load-zone modulation of these faults.
"""

from __future__ import annotations

import math
from abc import abstractmethod
from dataclasses import dataclass

import numpy as np

from ..geometry import DefectGeometry
from ..kernels.types import WINDOW_GRID, Pulses, Windows
from ..output import ImpactEvents
from ..schedule import CageSchedule
from .base import BallForce, Fault, merge, struck
from .impact import Impact
from .outer_race import sink_profile_st


@dataclass(frozen=True)
class Track:
    """One defect's meetings: crossings of L = cage psi + shaft theta through angle + j
    spacing; ``geometries[j % len]`` and ``kns`` the sink law and K_n of meeting j."""

    angle: float
    spacing: float
    cage: float
    shaft: float
    geometries: tuple[DefectGeometry, ...]
    kns: tuple[float, ...]


class MovingDefect(Fault):
    """Windows and impacts of defects that move with a rotating part."""

    holds_balls = True

    def __init__(self, n_balls: int, ball_force: BallForce, tracks: list[Track]) -> None:
        self.n_balls = n_balls
        self.spacing = 2.0 * math.pi / n_balls
        self.ball_force = ball_force
        self.tracks = tracks

    def warm(self) -> None:
        self.ball_force(0.0, 0)  # Eq. 22's solvers, what each meeting's load calls

    def meets(self, t: float) -> bool:
        """Whether the meeting at time ``t`` (s) happens (the defect on the ball's track;
        always, by default)."""
        return True

    @abstractmethod
    def ball_of(self, j: np.ndarray) -> np.ndarray:
        """Index (0-based) of the ball at meeting j."""

    @abstractmethod
    def meeting(self, j: int, f_co: float, rate: float) -> Impact:
        """The impact of meeting j with ball load f_co at L's rate (rad/s)."""

    @abstractmethod
    def projection(self, j: int, ball_angle: float) -> float:
        """cos of the impact line's angle from the load line."""

    def _rate(self, schedule: CageSchedule, track: Track, n: int) -> float:
        return track.cage * schedule.cage_speed(n) + track.shaft * schedule.shaft_speed(n)

    def events(self, schedule: CageSchedule, n_a: int, n_b: int
               ) -> tuple[ImpactEvents, Pulses, Windows]:
        dt = schedule.dt
        parts, windows = [], []
        varies = self.strike is not None and self.strike.varies
        for track in self.tracks:
            rate = self._rate(schedule, track, n_a)
            if n_b <= n_a or rate <= 0.0:
                continue
            half_max = max(g.theta_d for g in track.geometries) / 2.0 / (0.5 * rate)
            ahead = int(math.ceil(half_max / dt)) + 2
            js, tc = schedule.crossings(track.angle, track.spacing, n_a, n_b + ahead,
                                        track.cage, track.shaft)
            if not len(tc):
                continue
            balls = self.ball_of(js)
            psi = schedule.angles_at(tc / dt)
            loads, turn = (self.strike.at(schedule, tc) if varies
                           else ([None] * len(tc), np.zeros(len(tc))))
            rows = []
            for j, t, i, ps, load, a in zip(js, tc, balls, psi, loads, turn):
                g = track.geometries[int(j) % len(track.geometries)]
                r = self._rate(schedule, track, int(t / dt))
                half = g.theta_d / 2.0 / r
                if not (n_a * dt <= t - half < n_b * dt) or not self.meets(t):
                    continue
                ang = math.remainder(ps + i * self.spacing, 2.0 * math.pi)
                f_co = self.ball_force(ang - float(a), int(i),
                                       None if load is None else float(load))
                if f_co <= 0.0:
                    continue
                imp = self.meeting(int(j), f_co, r)
                s_t = sink_profile_st(f_co, imp.rf, g.theta_d, r)
                rows.append((t - half, t + half, i, g.theta_d, s_t, g.sink_ratio,
                             g.sink_radius, g.race_term,
                             track.kns[int(j) % len(track.kns)], t, imp,
                             self.projection(int(j), ang)))
            if not rows:
                continue
            cols = list(zip(*rows))
            windows.append(Windows(*(np.array(c, dtype=np.int64 if k == 2 else np.float64)
                                     for k, c in enumerate(cols[:9])),
                                   np.zeros((len(rows), WINDOW_GRID + 1, 4))))
            # the ball carried load at each meeting (f_co > 0 above): those with force strike
            part = struck(np.array(cols[9]), np.array(cols[2], dtype=np.int64) + 1,
                          list(cols[10]), np.array(cols[11]))
            if part is not None:
                parts.append(part)
        events, pulses = merge(parts)
        return events, pulses, Windows.concatenate(windows)


__all__ = ["MovingDefect", "Track"]
