"""The registry of formulations (equations of motion); one module per formulation.

    from bearing_sim_ros.physics.formulations import REGISTRY, get
    get("rig").supports     # frozenset({'linear_map', 'explicit', 'direct'})
"""

from __future__ import annotations

from ...errors import ParameterError
from . import grounded, paper, rig
from .base import DIRECT, EXPLICIT, LINEAR_MAP, Formulation

#: every formulation by name, in the order `bearing-sim params` lists them
REGISTRY: dict[str, Formulation] = {f.name: f for f in (rig.RIG, grounded.GROUNDED,
                                                        paper.PAPER)}
#: the Python side of each (equilibrium, stiffness matrix), by name
MODULES = {"rig": rig, "grounded": grounded, "paper": paper}

__all__ = ["DIRECT", "EXPLICIT", "LINEAR_MAP", "MODULES", "REGISTRY", "Formulation", "get"]


def get(name: str) -> Formulation:
    try:
        return REGISTRY[name]
    except KeyError:
        raise ParameterError("formulation", name, "one of " + ", ".join(REGISTRY)) from None
