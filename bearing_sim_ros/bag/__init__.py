"""Generic rosbag2/MCAP bag I/O, with no knowledge of the bearing stream.

- ``writer``: BagWriter, TopicInfo, metadata.yaml (version 9);
- ``options``: BagOptions (compression, chunk size, split);
- ``reader``: bag_metadata, iter_messages; ``reindex``: repair and rebuild metadata.yaml;
- ``cdr``: CDR encoding/decoding of PointCloud2 and String; ``pointfields``: table layouts;
- ``msgdefs``: ros2msg schema text from the ament index; ``qos``: QoS as rosbag2 stores it.
The names below load on first use (the writer needs mcap).
"""

from __future__ import annotations

import importlib

_EXPORTS = {"BagWriter": "writer", "TopicInfo": "writer", "BagOptions": "options",
            "bag_metadata": "reader", "iter_messages": "reader", "reindex": "reindex",
            "Qos": "qos"}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str):
    if name in _EXPORTS:
        return getattr(importlib.import_module(f".{_EXPORTS[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
