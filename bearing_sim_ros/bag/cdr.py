"""CDR (XCDR1, little endian) encoding of the few messages the project writes offline.

The offline bag generator writes the same bytes as the node publishes, without DDS
or rclpy: sensor_msgs/PointCloud2 (sample blocks and impacts), std_msgs/String
(stream_info), geometry_msgs Vector3Stamped (preview) and PolygonStamped (spectra).
tests/ros checks every byte against rclpy's serializer.
"""

from __future__ import annotations

import functools
import struct

HEADER = b"\x00\x01\x00\x00"  # CDR_LE, no options


class _Buffer:
    def __init__(self) -> None:
        self.parts: list[bytes] = []
        self.size = 0  # bytes after the encapsulation header

    def align(self, n: int) -> None:
        pad = (-self.size) % n
        if pad:
            self.parts.append(b"\x00" * pad)
            self.size += pad

    def raw(self, b: bytes) -> None:
        self.parts.append(b)
        self.size += len(b)

    def u8(self, v: int) -> None:
        self.raw(struct.pack("<B", v))

    def u32(self, v: int) -> None:
        self.align(4)
        self.raw(struct.pack("<I", v))

    def i32(self, v: int) -> None:
        self.align(4)
        self.raw(struct.pack("<i", v))

    def string(self, s: str) -> None:
        b = s.encode() + b"\x00"
        self.u32(len(b))
        self.raw(b)

    def bytes(self) -> bytes:
        return b"".join([HEADER, *self.parts])  # one copy of every part


def _header(buf: _Buffer, sec: int, nanosec: int, frame_id: str) -> None:
    buf.i32(sec)
    buf.u32(nanosec)
    buf.string(frame_id)


@functools.lru_cache(maxsize=64)
def _pointcloud2_head(frame_id: str, fields: tuple[tuple[str, int, int, int], ...],
                      is_bigendian: bool) -> tuple[bytes, tuple[int, ...]]:
    """A PointCloud2's CDR up to its data with zeros where a message's numbers go, and the
    byte offsets of those numbers (sec, nanosec, height, width, point_step, row_step, data
    size): the layout depends on the frame id and the fields only."""
    b = _Buffer()
    at = []

    def number(fn) -> None:
        b.align(4)
        at.append(len(HEADER) + b.size)
        fn(0)

    number(b.i32)
    number(b.u32)
    b.string(frame_id)
    number(b.u32)
    number(b.u32)
    b.u32(len(fields))
    for name, offset, datatype, count in fields:
        b.string(name)
        b.u32(offset)
        b.u8(datatype)
        b.u32(count)
    b.u8(1 if is_bigendian else 0)
    for _ in range(3):
        number(b.u32)
    return b.bytes(), tuple(at)


def encode_pointcloud2(sec: int, nanosec: int, frame_id: str, height: int, width: int,
                       fields: list[tuple[str, int, int, int]], is_bigendian: bool,
                       point_step: int, row_step: int, data, is_dense: bool) -> bytes:
    """sensor_msgs/msg/PointCloud2; ``fields`` as (name, offset, datatype, count); ``data``
    any C-contiguous buffer (a numpy array is copied once, into the message)."""
    data = memoryview(data).cast("B")
    template, at = _pointcloud2_head(frame_id, tuple(map(tuple, fields)), bool(is_bigendian))
    head = bytearray(template)
    for offset, fmt, value in zip(at, "iIIIIII", (sec, nanosec, height, width, point_step,
                                                  row_step, len(data))):
        struct.pack_into("<" + fmt, head, offset, value)
    return b"".join([head, data, b"\x01" if is_dense else b"\x00"])


def encode_vector3_stamped(sec: int, nanosec: int, frame_id: str, x: float, y: float,
                           z: float) -> bytes:
    """geometry_msgs/msg/Vector3Stamped."""
    b = _Buffer()
    _header(b, sec, nanosec, frame_id)
    b.align(8)
    b.raw(struct.pack("<ddd", x, y, z))
    return b.bytes()


def encode_polygon_stamped(sec: int, nanosec: int, frame_id: str, points) -> bytes:
    """geometry_msgs/msg/PolygonStamped; ``points``: a contiguous little-endian float32
    array of n rows (x, y, z), the polygon's geometry_msgs/Point32s."""
    b = _Buffer()
    _header(b, sec, nanosec, frame_id)
    b.u32(len(points))
    b.raw(memoryview(points).cast("B") if len(points) else b"")
    return b.bytes()


def encode_string(text: str) -> bytes:
    """std_msgs/msg/String."""
    b = _Buffer()
    b.string(text)
    return b.bytes()


class _Reader:
    def __init__(self, data: bytes) -> None:
        if data[:4] != HEADER:
            raise ValueError("not a little-endian CDR payload")
        self.data, self.off = data, 4

    def align(self, n: int) -> None:
        self.off += (-(self.off - 4)) % n

    def u8(self) -> int:
        v = self.data[self.off]
        self.off += 1
        return v

    def u32(self) -> int:
        self.align(4)
        v = int.from_bytes(self.data[self.off:self.off + 4], "little")
        self.off += 4
        return v

    def i32(self) -> int:
        self.align(4)
        v = int.from_bytes(self.data[self.off:self.off + 4], "little", signed=True)
        self.off += 4
        return v

    def string(self) -> str:
        n = self.u32()
        s = self.data[self.off:self.off + n - 1].decode()
        self.off += n
        return s

    def raw(self, n: int) -> bytes:
        b = self.data[self.off:self.off + n]
        self.off += n
        return b


def decode_pointcloud2(data: bytes):
    """(stamp ns, frame_id, rows) of a PointCloud2 table, without ROS libraries."""
    import numpy as np

    from .pointfields import table_dtype

    r = _Reader(data)
    sec, nsec, frame = r.i32(), r.u32(), r.string()
    _height, width = r.u32(), r.u32()
    fields = []
    for _ in range(r.u32()):
        name = r.string()
        offset = r.u32()
        datatype = r.u8()
        count = r.u32()
        fields.append((name, offset, datatype, count))
    r.u8()  # is_bigendian
    point_step, _row_step = r.u32(), r.u32()
    payload = r.raw(r.u32())
    rows = np.frombuffer(payload, dtype=table_dtype(fields, point_step), count=width)
    return sec * 1_000_000_000 + nsec, frame, rows


def decode_string(data: bytes) -> str:
    """The text of a std_msgs/String."""
    return _Reader(data).string()
