"""Message conversion: stamped tables of :mod:`bearing_sim_ros.stream` to PointCloud2.

Blocks are sensor_msgs/PointCloud2 used as a typed table, one row per sample
(docs/interfaces.md): header.stamp is the acquisition time of the first sample,
the fields name the channels. Consumers decode with :func:`decode_table`.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from builtin_interfaces.msg import Time
from geometry_msgs.msg import Vector3Stamped
from sensor_msgs.msg import PointCloud2, PointField

from ..bag.pointfields import point_fields, table_dtype


def ns_to_time(ns: int) -> Time:
    return Time(sec=int(ns // 1_000_000_000), nanosec=int(ns % 1_000_000_000))


def time_to_ns(t: Time) -> int:
    return int(t.sec) * 1_000_000_000 + int(t.nanosec)


@lru_cache(maxsize=64)
def _fields(dtype: np.dtype) -> tuple[PointField, ...]:
    """The PointFields of a table dtype, built once per layout (messages share them: a
    message's fields are only read)."""
    return tuple(PointField(name=n, offset=o, datatype=d, count=c)
                 for n, o, d, c in point_fields(dtype))


def table_message(stamp_ns: int, frame_id: str, rows: np.ndarray) -> PointCloud2:
    msg = PointCloud2()
    msg.header.stamp = ns_to_time(stamp_ns)
    msg.header.frame_id = frame_id
    msg.height = 1
    msg.width = int(rows.shape[0])
    msg.fields = list(_fields(rows.dtype))
    msg.is_bigendian = False
    msg.point_step = rows.dtype.itemsize
    msg.row_step = msg.point_step * msg.width
    msg.data = rows.tobytes()
    msg.is_dense = True
    return msg


def decode_table(msg: PointCloud2) -> np.ndarray:
    """The rows of a PointCloud2 table as a numpy structured array."""
    dtype = table_dtype([(f.name, f.offset, f.datatype, f.count) for f in msg.fields],
                        msg.point_step)
    return np.frombuffer(bytes(msg.data), dtype=dtype, count=msg.width)


def vector3_message(stamp_ns: int, frame_id: str, row) -> Vector3Stamped:
    """A preview row (x, y, z; stream/preview.py) as geometry_msgs/Vector3Stamped."""
    msg = Vector3Stamped()
    msg.header.stamp = ns_to_time(stamp_ns)
    msg.header.frame_id = frame_id
    msg.vector.x, msg.vector.y, msg.vector.z = float(row["x"]), float(row["y"]), float(row["z"])
    return msg

