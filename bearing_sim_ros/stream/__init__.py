"""From the simulator to stamped tables: the one path for the node and offline bags.

- ``contract``: topic names (relative to the node), types, QoS, table dtypes, stream_info;
- ``tables``: stamped tables and the stamp arithmetic;
- ``sample_stream``: SampleStream (simulator + virtual DAQ -> tables).
The names below load on first use (the contract does not need the compiled kernels).
"""

from __future__ import annotations

import importlib

_EXPORTS = {"SampleStream": "sample_stream", "Table": "tables", "history_depth": "tables",
            "sample_offset_ns": "tables", "contract": None}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str):
    if name == "contract":
        return importlib.import_module(".contract", __name__)
    if name in _EXPORTS:
        return getattr(importlib.import_module(f".{_EXPORTS[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
