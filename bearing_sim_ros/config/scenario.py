"""A scenario: the model, DAQ and node settings of one run, from parameter files.

    scenario = load_scenario(["config/default.yaml"], ["radial_load=500"])
    scenario.model.radial_load, scenario.daq.daq_rate, scenario.node.chunk_period

The CLI and the bearing_sim node read the same names; a name that none of the three
groups declares is an error naming the closest valid one.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Iterable, Mapping, Sequence

from .. import specs
from ..daq.parameters import DaqParameters
from ..errors import UnknownParameterError
from ..physics.parameters import ModelParameters
from ..specs import ParameterEntry
from .files import parse_assignment, read_parameter_files, without_rcl_names
from .settings import NodeSettings

#: (dataclass, group) of every parameter of the bearing_sim node; names are unprefixed
GROUPS = ((ModelParameters, "model"), (DaqParameters, "daq"), (NodeSettings, "node"))


@dataclass(frozen=True)
class Scenario:
    model: ModelParameters
    daq: DaqParameters
    node: NodeSettings

    def to_flat(self) -> dict[str, Any]:
        return {**self.model.to_flat(), **self.daq.to_flat(), **specs.to_flat(self.node)}


def all_entries() -> list[tuple[str, ParameterEntry]]:
    """(group, entry) of every parameter the bearing_sim node declares."""
    return [(group, e) for cls, group in GROUPS for e in specs.parameter_specs(cls)]


def scenario_from_flat(values: Mapping[str, Any]) -> Scenario:
    """A validated Scenario from ``{dotted_name: value}``; missing names keep defaults."""
    entries = all_entries()
    group_of = {e.name: g for g, e in entries}
    parts: dict[str, dict[str, Any]] = {"model": {}, "daq": {}, "node": {}}
    for name, value in values.items():
        if name not in group_of:
            raise UnknownParameterError(name, sorted(group_of))
        parts[group_of[name]][name] = value
    return Scenario(specs.from_flat(parts["model"], ModelParameters),
                    specs.from_flat(parts["daq"], DaqParameters),
                    specs.from_flat(parts["node"], NodeSettings))


def load_scenario(files: Iterable[str] = (), assignments: Sequence[str] = ()) -> Scenario:
    """Parameter files (later ones override earlier ones), then ``name=value`` overrides."""
    flat: dict[str, Any] = read_parameter_files(files)
    for text in assignments:
        name, value = parse_assignment(text)
        flat[name] = value
    return scenario_from_flat(without_rcl_names(flat))
