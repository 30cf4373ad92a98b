"""bearing_sim_ros: a virtual accelerometer for a ball bearing (README.md, DEVELOPERS.md).

Packages, lowest first: errors, specs; physics/ (numpy, scipy, numba); daq/; config/;
stream/; bag/ (generic rosbag2/MCAP I/O); monitor/; offline/; plots/ (matplotlib);
ros/ (the only rclpy user); cli/ (the bearing-sim command).
"""

from ._allocator import configure as _configure_allocator
from ._numba_cache import configure as _configure_numba_cache

_configure_numba_cache()
_configure_allocator()

#: the Python API's entry points, loaded on first use
__all__ = ["iter_blocks", "load_bag", "open_dataset"]


def __getattr__(name: str):
    if name == "open_dataset":
        from .offline.dataset import open_dataset
        return open_dataset
    if name in __all__:
        from .offline import load
        return getattr(load, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
