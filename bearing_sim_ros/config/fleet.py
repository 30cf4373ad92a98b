"""A fleet: several virtual bearings in one process (the fleet node, ros/fleet_node.py).

    bearings:
      pump_de:                       # a ROS name: its topics are /pump_de/bearing_sim/...
        params: [default.yaml]       # parameter files, relative to this file (optional)
        set: {speed_rpm: 1480.0}     # then single parameters (optional)
      fan:
        set: {defect.enabled: false, daq_rate: 12800.0}

Every bearing is a full scenario (the bearing_sim node's parameters), validated here; a bad
name, file or value is an error naming the bearing.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from ..errors import BearingSimError, ConfigFileError
from .files import read_parameter_files, without_rcl_names
from .scenario import Scenario, scenario_from_flat

#: a bearing's name: one ROS name token (it becomes the namespace of its topics)
NAME = re.compile(r"[A-Za-z][A-Za-z0-9_]*\Z")


@dataclass(frozen=True)
class FleetMember:
    name: str
    scenario: Scenario

    @property
    def fqn(self) -> str:
        """The fully qualified name a bearing_sim node in the member's namespace would
        have: the prefix of its topics."""
        return f"/{self.name}/bearing_sim"


def load_fleet(path: str | Path) -> list[FleetMember]:
    p = Path(path)
    try:
        doc = yaml.safe_load(p.read_text(encoding="utf-8"))
    except OSError as e:
        raise ConfigFileError(f"cannot read fleet file {p}: {e.strerror}") from None
    except (UnicodeDecodeError, yaml.YAMLError) as e:
        raise ConfigFileError(f"fleet file {p} is not YAML text: {e}") from None
    bearings = doc.get("bearings") if isinstance(doc, dict) else None
    if not isinstance(bearings, dict) or not bearings:
        raise ConfigFileError(f"fleet file {p}: expected a mapping 'bearings: {{name: ...}}' "
                              "with at least one bearing")
    out = []
    for name, spec in bearings.items():
        if not isinstance(name, str) or not NAME.match(name):
            raise ConfigFileError(f"fleet file {p}: bearing name {name!r} is not a ROS name "
                                  "(a letter, then letters, digits or _)")
        spec = spec or {}
        if not isinstance(spec, dict) or set(spec) - {"params", "set"}:
            raise ConfigFileError(f"fleet file {p}: bearing {name}: expected 'params' (a list "
                                  "of parameter files) and/or 'set' (a mapping)")
        files = spec.get("params") or []
        sets = spec.get("set") or {}
        if not isinstance(files, list) or not isinstance(sets, dict):
            raise ConfigFileError(f"fleet file {p}: bearing {name}: 'params' must be a list "
                                  "and 'set' a mapping")
        try:
            flat: dict[str, Any] = read_parameter_files([p.parent / f for f in files])
            flat.update(sets)
            scenario = scenario_from_flat(without_rcl_names(flat))
        except BearingSimError as e:
            raise ConfigFileError(f"fleet file {p}: bearing {name}: {e}") from None
        if scenario.node.time_mode != "realtime":
            raise ConfigFileError(f"fleet file {p}: bearing {name}: time_mode "
                                  f"'{scenario.node.time_mode}': a fleet runs in real time")
        out.append(FleetMember(name, scenario))
    return out


__all__ = ["FleetMember", "load_fleet"]
