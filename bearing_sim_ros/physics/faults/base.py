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

from abc import ABC, abstractmethod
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
#: (``ball_force(angle, ball=0)``, ``ball`` its 0-based index: the balls may differ in size,
#: bearing.ball_size_spread), from physics.derived
BallForce = Callable[..., float]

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


__all__ = ["BallForce", "Fault", "merge"]
