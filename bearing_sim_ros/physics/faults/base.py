"""What a fault supplies to the model: derived constants, a compiled contribution to the
quasi-static solve, and its events (impacts, and the windows in which a moving defect holds
a ball).

A fault type is one module of this package with one class derived from :class:`Fault`,
listed in :data:`bearing_sim_ros.physics.faults.REGISTRY`. Its parameters are a group of
``ModelParameters`` (``defect.*`` for the outer race, ``inner_defect.*``,
``ball_defect.*``). A stationary fault (the outer race) contributes to the phase table
through ``kernels/quasi_static.py``; a moving one (it turns with the shaft or the ball)
gives windows in which the kernels solve Eq. 22 directly with its sink. Impacts become force
pulses of the integrator.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import Callable

import numpy as np

from ..kernels.types import Pulses, Windows
from ..output import ImpactEvents
from ..schedule import CageSchedule


class Fault(ABC):
    """One derived fault (its parameters already turned into constants)."""

    #: registry name, e.g. "outer_race"
    name: str = ""
    #: the label a dataset and the monitor use (outer race, inner race, rolling element)
    label: str = ""
    #: what its impacts meet (set by physics.derived: the load, constant F_r unless
    #: forcing.bearing_share, and the cross-axis transmission)
    strike: "Strike | None" = None

    def project(self, angle: float) -> float:
        """The load-line part of a unit impact along ``angle`` (rad from the load line)."""
        return math.cos(angle) if self.strike is None else self.strike.project(angle)

    #: whether it gives windows (a moving defect holding a ball: the kernels solve Eq. 22
    #: there, kernels/quasi_static.fill_window_tables)
    holds_balls: bool = False

    def warm(self) -> None:
        """Load the compiled functions its events call (numba: at their first call), so
        that a stream on a clock does not wait for them in its first chunk; no state
        changes. Nothing by default."""

    def add_housing_noise(self, schedule: CageSchedule, n0: int, n: int,
                          a_h: np.ndarray) -> None:
        """Add what it adds to the housing's acceleration in steps [n0, n0 + n) to ``a_h``
        (m/s^2, a function of the absolute steps: any chunking gives the same). Nothing by
        default."""

    @abstractmethod
    def events(self, schedule: CageSchedule, n_a: int, n_b: int
               ) -> tuple[ImpactEvents, Pulses, Windows]:
        """(impact events, force pulses, windows) whose start lies in steps [n_a, n_b)."""

    @property
    @abstractmethod
    def crossing_time(self) -> float:
        """Time from a ball's entry into the fault to its impact (s): how far before an
        impact the fault's first effect on the signal can come (monitor attribution)."""


#: the healthy bearing's load (N) on a ball standing at an angle from the load line
#: (``ball_force(angle, ball=0, load=None)``, ``ball`` its 0-based index: the balls may differ
#: in size, bearing.ball_size_spread; ``load`` the bearing's radial load, None: F_r), from
#: physics.derived (a BallLoad: also ``grid(angles, loads, ball)``, the same over a grid)
BallForce = Callable[..., float]


@dataclass(frozen=True)
class Strike:
    """What an impact meets: the bearing's radial load F_r (along the load line) plus share x
    the shaft forcing f1 e^(i theta) + f2 e^(2 i theta) at the shaft angle of the impact, as
    a vector in the bearing's plane (forcing.bearing_share), and the housing's cross-axis
    transmission kappa of the impact's transverse part (structure.cross_axis;
    docs/model.md)."""

    radial_load: float
    share: float = 0.0
    f1: complex = 0j
    f2: complex = 0j
    cross_axis: float = 0.0
    side: float = 0.0

    def project(self, angle: float) -> float:
        """The load-line part of a unit impact along ``angle`` (rad from the load line):
        cos(angle), or with the cross-axis transmission kappa the magnitude
        sqrt(cos^2 + kappa^2 sin^2) with the sign of cos."""
        c = math.cos(angle)
        if self.cross_axis == 0.0:
            return c
        return math.copysign(math.hypot(c, self.cross_axis * math.sin(angle)), c)

    @property
    def varies(self) -> bool:
        return self.side != 0.0 or (self.share > 0.0 and (self.f1 != 0 or self.f2 != 0))

    def resultant(self, theta: np.ndarray) -> np.ndarray:
        """The load's vector (complex, N; real: along the load line) at shaft angles
        ``theta`` (rad)."""
        e = np.exp(1j * np.asarray(theta, dtype=np.float64))
        return (self.radial_load + 1j * self.side) + self.share * (self.f1 * e
                                                                    + self.f2 * e * e)

    def at(self, schedule: CageSchedule, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(load, direction) at times ``t`` (s): the magnitude (N, >= 0) and the angle (rad
        from the load line) of the resultant of F_r and share x the shaft forcing, both of
        its components (the unbalance turns with the shaft: across the load line it turns
        the load zone, along it it loads or unloads it). A ball's load at angle psi is then
        the healthy distribution's at psi - direction under the load (Eq. 22 about the
        resultant's line; docs/model.md, what an impact meets)."""
        t = np.asarray(t, dtype=np.float64)
        if not self.varies:
            return np.full(t.shape, self.radial_load), np.zeros(t.shape)
        total = self.resultant(schedule.shaft_angles_at(t / schedule.dt))
        return np.abs(total), np.angle(total)


def struck(t: np.ndarray, ball: np.ndarray, impacts: list, projection
           ) -> tuple[ImpactEvents, Pulses] | None:
    """The impact events and force pulses of balls ``ball`` (1-based) striking at times
    ``t``, each with its Impact (faults/impact.py); those without force or whose ball
    carried no load are left out (None if none is left). ``projection``: the load-line part
    of each pulse (one value, or one per impact)."""
    keep = np.array([m.force > 0.0 and m.contact_force > 0.0 for m in impacts], dtype=bool)
    if not keep.any():
        return None
    kept = [m for m, k in zip(impacts, keep) if k]
    ev = ImpactEvents(t[keep], np.asarray(ball, dtype=np.int64)[keep],
                      *(np.array([getattr(m, f) for m in kept])
                        for f in ("force", "x_cmax", "velocity", "duration")))
    proj = np.asarray(projection)[keep] if np.ndim(projection) else projection
    return ev, Pulses(ev.t, ev.duration.copy(), ev.force * proj)


def merge(parts: list[tuple[ImpactEvents, Pulses]]) -> tuple[ImpactEvents, Pulses]:
    """Impact events and pulses of several sources in time order."""
    if not parts:
        return ImpactEvents.empty(), Pulses.empty()
    if len(parts) == 1:
        return parts[0]
    events = ImpactEvents.concatenate([e for e, _ in parts])
    pulses = Pulses.concatenate([p for _, p in parts])
    order = np.argsort(events.t, kind="stable")
    return events.select(order), Pulses(*(a[order] for a in pulses))


__all__ = ["BallForce", "Fault", "Strike", "merge", "struck"]
