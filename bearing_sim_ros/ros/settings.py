"""Node settings (no rclpy here, so the CLI can know every parameter name)."""

from __future__ import annotations

from dataclasses import dataclass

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


#: (dataclass, group) of every parameter the node declares; names are unprefixed
GROUPS = ((ModelParameters, "model"), (DaqParameters, "daq"), (NodeParameters, "node"))
#: parameters that cannot change while the node runs (reason in the rejection)
READ_ONLY = {"dt": "the time step is fixed while running",
             "daq_rate": "the DAQ rate is fixed while running; restart the node",
             "chunk_period": "fixed while running", "max_block_samples": "fixed while running",
             "time_mode": "fixed while running", "reliable": "QoS is fixed while running",
             "qos_depth": "QoS is fixed while running", "frame_id": "fixed while running"}




def node_parameter_names() -> set[str]:
    """Names declared by the node besides the model's (DAQ and node settings)."""
    return {e.name for cls, group in GROUPS if group != "model"
            for e in specs.parameter_specs(cls)}


def all_entries() -> list[tuple[str, ParameterEntry]]:
    out = []
    for cls, group in GROUPS:
        out.extend((group, e) for e in specs.parameter_specs(cls))
    return out
