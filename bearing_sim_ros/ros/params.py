"""ROS parameters declared from the spec dataclasses (one source of truth).

Every parameter is declared with a ParameterDescriptor holding its description, unit,
source and range; the values a node reads back are validated by building the frozen
dataclasses, so a bad value is an error naming field, value and range.
"""

from __future__ import annotations

from typing import Any, Container, Iterable

from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
from rclpy.node import Node
from rclpy.parameter import Parameter

from .. import specs
from ..config.scenario import Scenario, all_entries, scenario_from_flat
from ..config.settings import READ_ONLY, MonitorSettings, RecorderSettings
from ..errors import UnknownParameterError
from ..specs import ParameterEntry


def _descriptor(entry: ParameterEntry, read_only: bool = False) -> ParameterDescriptor:
    s = entry.spec
    text = s.description + (f" [{s.unit}]" if s.unit and s.unit != "1" else "")
    if s.choices:
        text += " (" + s.describe_range() + ")"
    if s.source:
        text += f" Default from: {s.source}."
    # integers accept a float from a file (2e4; checked by the dataclasses); a float is a
    # float, an integer set at runtime is converted before rclpy checks the type
    numeric = entry.type is int
    d = ParameterDescriptor(description=text, read_only=read_only, dynamic_typing=numeric,
                            additional_constraints=s.describe_range() if (
                                s.minimum is not None or s.choices) else "")
    if entry.type is float and s.minimum is not None:
        d.floating_point_range = [FloatingPointRange(from_value=float(s.minimum),
                                                     to_value=float(s.maximum), step=0.0)]
    elif entry.type is int and s.minimum is not None:
        d.integer_range = [IntegerRange(from_value=int(s.minimum), to_value=int(s.maximum),
                                        step=1)]
    return d


def _default(entry: ParameterEntry) -> Any:
    return list(entry.default) if entry.type is tuple else entry.default


def declare_entries(node: Node, entries: Iterable[ParameterEntry],
                    read_only: Container[str] = ()) -> None:
    """Declare each parameter with its default and descriptor (``read_only`` names cannot
    change while the node runs); a float parameter given an integer stays a float."""
    entries = list(entries)
    floats = {e.name for e in entries if e.type is float}
    # rclpy keeps the start-up overrides here (no public setter): an integer from a file or
    # `-p` for a float parameter becomes the float it means before it is declared
    overrides = getattr(node, "_parameter_overrides", {})
    for name in floats & set(overrides):
        if overrides[name].type_ == Parameter.Type.INTEGER:
            overrides[name] = Parameter(name, Parameter.Type.DOUBLE, float(overrides[name].value))
    for e in entries:
        node.declare_parameter(e.name, _default(e), _descriptor(e, e.name in read_only))

    def floats_stay_floats(params: list[Parameter]) -> list[Parameter]:
        return [Parameter(p.name, Parameter.Type.DOUBLE, float(p.value))
                if p.name in floats and p.type_ == Parameter.Type.INTEGER else p
                for p in params]

    node.add_pre_set_parameters_callback(floats_stay_floats)


def current_values(node: Node, names: Iterable[str]) -> dict[str, Any]:
    return {n: node.get_parameter(n).value for n in names}


def refuse_unknown_overrides(node: Node, declared: Iterable[str]) -> None:
    """An override (``-p name:=value`` or a parameter file) that names no declared parameter
    is refused with the closest valid name: rclpy would ignore it and run on the default.
    ``use_sim_time`` and rclpy's QoS overrides are rclpy's own; a name of one of the
    package's other nodes is let through (a ``/**`` section of a file shared by the three
    applies to each)."""
    known = set(declared) | {"use_sim_time"}
    others = {e.name for _, e in all_entries()} | {
        e.name for cls in (RecorderSettings, MonitorSettings) for e in specs.parameter_specs(cls)}
    # rclpy keeps the overrides it parsed for this node in this attribute (no public getter)
    for name in getattr(node, "_parameter_overrides", {}):
        if name not in known | others and not name.startswith("qos_overrides."):
            raise UnknownParameterError(name, sorted(known))


def declare_scenario(node: Node) -> Scenario:
    """Declare every model, DAQ and node parameter of bearing_sim; the validated values.
    The DAQ and node settings and the names of READ_ONLY are read-only."""
    groups = all_entries()
    entries = [e for _, e in groups]
    fixed = set(READ_ONLY) | {e.name for g, e in groups if g != "model"}
    declare_entries(node, entries, fixed)
    refuse_unknown_overrides(node, [e.name for e in entries])
    return scenario_from_flat(current_values(node, [e.name for e in entries]))


def declare_settings(node: Node, cls: type) -> Any:
    """Declare the fields of a settings dataclass (config/settings.py), read-only (these
    nodes take their settings at start-up); the validated values."""
    entries = specs.parameter_specs(cls)
    declare_entries(node, entries, {e.name for e in entries})
    refuse_unknown_overrides(node, [e.name for e in entries])
    return specs.from_flat(current_values(node, [e.name for e in entries]), cls)
