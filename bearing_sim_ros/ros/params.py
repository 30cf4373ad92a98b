"""ROS parameter declaration from the dataclass specs (one source of truth).

Every model, DAQ and node parameter is declared with a ParameterDescriptor holding
its description, unit, source and range; the values the node reads back are
validated by building the frozen dataclasses, so a bad value is an error naming
field, value and range.
"""

from __future__ import annotations

from typing import Any, Iterable

from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
from rclpy.node import Node

from .. import specs
from ..specs import ParameterEntry
from ..daq.parameters import DaqParameters
from ..physics.parameters import ModelParameters
from .settings import NodeParameters, all_entries


def _descriptor(entry: ParameterEntry) -> ParameterDescriptor:
    s = entry.spec
    text = s.description + (f" [{s.unit}]" if s.unit and s.unit != "1" else "")
    if s.choices:
        text += " (" + s.describe_range() + ")"
    if s.source:
        text += f" Default from: {s.source}."
    # numbers accept int or float from files (coerced and checked by the dataclasses)
    numeric = entry.type in (int, float)
    d = ParameterDescriptor(description=text, read_only=False, dynamic_typing=numeric,
                            additional_constraints=s.describe_range() if (
                                s.minimum is not None or s.choices) else "")
    if entry.type is float and s.minimum is not None:
        d.floating_point_range = [FloatingPointRange(from_value=float(s.minimum),
                                                     to_value=float(s.maximum), step=0.0)]
    elif entry.type is int and s.minimum is not None:
        d.integer_range = [IntegerRange(from_value=int(s.minimum), to_value=int(s.maximum),
                                        step=1)]
    return d


def declare_all(node: Node) -> None:
    """Declare every parameter with its default and descriptor."""
    for _, e in all_entries():
        node.declare_parameter(e.name, e.default, _descriptor(e))


def read_groups(values: dict[str, Any]) -> tuple[ModelParameters, DaqParameters, NodeParameters]:
    """Validated dataclasses from ``{name: value}`` (all declared names)."""
    parts: dict[str, dict[str, Any]] = {"model": {}, "daq": {}, "node": {}}
    for group, e in all_entries():
        if e.name in values:
            parts[group][e.name] = values[e.name]
    return (specs.from_flat(parts["model"], ModelParameters),
            specs.from_flat(parts["daq"], DaqParameters),
            specs.from_flat(parts["node"], NodeParameters))


def current_values(node: Node, names: Iterable[str] | None = None) -> dict[str, Any]:
    names = list(names) if names is not None else [e.name for _, e in all_entries()]
    return {n: node.get_parameter(n).value for n in names}
