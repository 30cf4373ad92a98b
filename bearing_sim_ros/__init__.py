"""bearing_sim_ros: a virtual accelerometer for a ball bearing (README.md, DEVELOPERS.md).

Packages, lowest first: errors, specs; physics/ (numpy, scipy, numba); daq/; config/;
stream/; bag/ (generic rosbag2/MCAP I/O); monitor/; offline/; plots/ (matplotlib);
ros/ (the only rclpy user); cli/ (the bearing-sim command).
"""

from ._numba_cache import configure as _configure_numba_cache

_configure_numba_cache()
