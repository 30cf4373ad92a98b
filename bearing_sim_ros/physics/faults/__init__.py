"""The registry of fault types; one module per fault type.

A fault type supplies its derived constants, its compiled contribution to the
quasi-static solve and its impacts (faults/base.py). Today: the paper's localized
outer-race defect (``defect.*`` parameters).
"""

from __future__ import annotations

from .base import Fault
from .outer_race import OuterRaceDefect

#: fault types by name
REGISTRY: dict[str, type[Fault]] = {OuterRaceDefect.name: OuterRaceDefect}

__all__ = ["REGISTRY", "Fault", "OuterRaceDefect"]
