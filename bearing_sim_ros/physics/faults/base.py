"""What a fault supplies to the model: derived constants, a compiled contribution to the
quasi-static solve, and its impacts.

A fault type is one module of this package with one class derived from :class:`Fault`,
listed in :data:`bearing_sim_ros.physics.faults.REGISTRY`. Its parameters are a group of
``ModelParameters`` (``defect.*`` for the outer race); its compiled contribution is called
from ``kernels/quasi_static.py``; its impacts become force pulses of the integrator.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import Callable

from ..schedule import CageSchedule


class Fault(ABC):
    """One derived fault (its parameters already turned into constants)."""

    #: registry name, e.g. "outer_race"
    name: str = ""

    @property
    @abstractmethod
    def constants(self):
        """The NamedTuple the compiled quasi-static solve reads (kernels/types.py)."""

    @abstractmethod
    def impacts(self, schedule: CageSchedule, n_a: int, n_b: int):
        """(events, pulses) of the impacts whose contact starts in steps [n_a, n_b)."""

    @property
    @abstractmethod
    def crossing_time(self) -> float:
        """Time from a ball's entry into the fault to its impact (s): how far before an
        impact the fault's first effect on the signal can come (monitor attribution)."""


#: the healthy bearing's load on the ball at a cage angle, supplied by physics.derived
BallForce = Callable[[float], float]

__all__ = ["BallForce", "Fault"]
