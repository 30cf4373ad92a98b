"""The registry of formulations (equations of motion); one module per formulation.

    from bearing_sim_ros.physics.formulations import REGISTRY, get
    get("rig").supports     # frozenset({'linear_map', 'explicit', 'direct'})
"""

from __future__ import annotations

from ...errors import ParameterError
from .base import DIRECT, EXPLICIT, LINEAR_MAP, Formulation
from .rig import RIG

#: every formulation by name, in the order `bearing-sim params` lists them
REGISTRY: dict[str, Formulation] = {f.name: f for f in (RIG,)}

__all__ = ["DIRECT", "EXPLICIT", "LINEAR_MAP", "REGISTRY", "Formulation", "get"]


def get(name: str) -> Formulation:
    try:
        return REGISTRY[name]
    except KeyError:
        raise ParameterError("formulation", name, "one of " + ", ".join(REGISTRY)) from None
