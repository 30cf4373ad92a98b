"""Offline work on the stream, without a ROS graph.

- ``record``: bags of the node's topics on a simulated timeline (``bearing-sim record``);
- ``npz``: the ``bearing-sim simulate`` file format;
- ``readback``: the one loop that decodes a recorded stream (iter_stream, read_stream);
- ``load``: the public loader, load_bag and iter_blocks (every channel, segments, gaps);
- ``analyze``: the monitor over a bag (``bearing-sim analyze``);
- ``summary``: spectral peaks for the run summary; ``paths``: default output names.
"""

__all__ = ["analyze", "load", "npz", "paths", "readback", "record", "summary"]
