"""ROS parameter declaration from the dataclass specs (one source of truth).

Every model, DAQ and node parameter is declared with a ParameterDescriptor holding
its description, unit, source and range; the values the node reads back are
validated by building the frozen dataclasses, so a bad value is an error naming
field, value and range.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Iterable

from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
from rclpy.node import Node

from .. import specs
from ..daq.parameters import DaqParameters
from ..physics.parameters import ModelParameters
from ..specs import ParameterEntry
from ..specs import param as _p


@dataclass(frozen=True)
class NodeParameters:
    """How the node runs: pacing, block size, QoS, time source."""

    chunk_period: float = _p(0.02, "Simulated time per chunk (and timer period in real time)",
                             "s", 0.005, 0.2)
    max_block_samples: int = _p(20000, "Largest block per message (bigger chunks are split): "
                                "20000 samples = 200 KB, below Fast DDS's 512 KB shared-memory "
                                "segment", "", 100, 200000)
    time_mode: str = _p("realtime", "'realtime': paced by the node clock, stamps on it; "
                        "'fast': as fast as possible, stamps on the simulated timeline, "
                        "/clock published", "", choices=("realtime", "fast"))
    reliable: bool = _p(True, "Reliable QoS (lossless recording); false: sensor-data QoS "
                        "(best effort)", "")
    qos_depth: int = _p(0, "History depth of the block topic; 0: enough for 2 s of blocks",
                        "", 0, 100000)
    frame_id: str = _p("bearing_housing", "frame_id of every message", "")
    scenario: str = _p("default", "Scenario name, reported in /diagnostics and stream_info", "")

    def __post_init__(self) -> None:
        specs.validate_ranges(self)


#: (prefix, dataclass) of every declared group; model names are unprefixed
GROUPS = ((ModelParameters, "model"), (DaqParameters, "daq"), (NodeParameters, "node"))
#: parameters that cannot change while the node runs (reason in the rejection)
READ_ONLY = {"dt": "the time step is fixed while running",
             "daq_rate": "the DAQ rate is fixed while running; restart the node",
             "chunk_period": "fixed while running", "max_block_samples": "fixed while running",
             "time_mode": "fixed while running", "reliable": "QoS is fixed while running",
             "qos_depth": "QoS is fixed while running", "frame_id": "fixed while running"}


def all_entries() -> list[tuple[str, ParameterEntry]]:
    out = []
    for cls, group in GROUPS:
        out.extend((group, e) for e in specs.parameter_specs(cls))
    return out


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
