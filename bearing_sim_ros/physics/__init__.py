"""The physics core: numpy, scipy and numba only.

    from bearing_sim_ros.physics import ModelParameters, Simulator
    sim = Simulator(ModelParameters().with_updates({"radial_load": 500.0}))
    chunk = sim.advance(0.05)

Modules: parameters (the inputs), kinematics, contact, lubrication, derived (constants of
one parameter set), schedule (the cage's timeline), faults/ (one module per fault type),
formulations/ (one module per set of equations of motion), kernels/ (compiled), load
(Eq. 22 for analysis), output (Chunk, ImpactEvents), simulator. The names below are loaded
on first use, so importing the parameters does not load the compiled kernels.
"""

from __future__ import annotations

import importlib

_EXPORTS = {
    "ModelParameters": "parameters", "parameter_specs": "parameters", "from_flat": "parameters",
    "Simulator": "simulator", "METHODS": "simulator",
    "Chunk": "output", "ImpactEvents": "output",
    "DerivedConstants": "derived", "derive": "derived",
    "Kinematics": "kinematics", "kinematics": "kinematics",
    "CageSchedule": "schedule",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str):
    if name in _EXPORTS:
        return getattr(importlib.import_module(f".{_EXPORTS[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
