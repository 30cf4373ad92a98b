"""The registry of fault types; one module per fault type.

A fault type supplies its derived constants, its contribution to the quasi-static solve
and its events (faults/base.py): the paper's localized outer-race defect (``defect.*``,
stationary: part of the phase table), the inner-race defect (``inner_defect.*``) and the
rolling-element defect (``ball_defect.*``), which move and act through windows
(faults/moving.py). Several can be on at once.
"""

from __future__ import annotations

from .base import Fault
from .inner_race import InnerRaceDefect
from .outer_race import OuterRaceDefect
from .rolling_element import BallDefect

#: fault types by name
REGISTRY: dict[str, type[Fault]] = {c.name: c for c in (OuterRaceDefect, InnerRaceDefect,
                                                         BallDefect)}
#: the parameter group of each fault type
GROUPS = {OuterRaceDefect.name: "defect", InnerRaceDefect.name: "inner_defect",
          BallDefect.name: "ball_defect"}

__all__ = ["BallDefect", "Fault", "GROUPS", "InnerRaceDefect", "OuterRaceDefect", "REGISTRY"]
