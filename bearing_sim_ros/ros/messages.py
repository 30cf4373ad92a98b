"""Message conversion: DAQ blocks and impacts to common_interfaces messages.

Blocks are sensor_msgs/PointCloud2 used as a typed table, one row per sample
(docs/interfaces.md): header.stamp is the acquisition time of the first sample,
the fields name the channels. Consumers decode with :func:`block_dtype`.
"""

from __future__ import annotations

import json
from fractions import Fraction

import numpy as np
from builtin_interfaces.msg import Time
from sensor_msgs.msg import PointCloud2, PointField

#: channels of an acceleration block: (field, numpy dtype, unit)
BLOCK_FIELDS = (("housing_accel", "<f4", "m/s^2"), ("shaft_accel", "<f4", "m/s^2"),
                ("n_lz", "u1", "1"), ("clipped", "u1", "1"))
IMPACT_FIELDS = (("ball", "u1", "1"), ("force", "<f8", "N"), ("x_cmax", "<f8", "m"),
                 ("velocity", "<f8", "m/s"), ("duration", "<f8", "s"))
_DATATYPE = {"<f4": PointField.FLOAT32, "<f8": PointField.FLOAT64, "u1": PointField.UINT8}
_NP = {PointField.FLOAT32: "<f4", PointField.FLOAT64: "<f8", PointField.UINT8: "u1"}


def _layout(fields) -> tuple[np.dtype, list[PointField]]:
    dtype = np.dtype([(name, code) for name, code, _ in fields])
    pf = [PointField(name=name, offset=dtype.fields[name][1], datatype=_DATATYPE[code], count=1)
          for name, code, _ in fields]
    return dtype, pf


BLOCK_DTYPE, _BLOCK_POINTFIELDS = _layout(BLOCK_FIELDS)
IMPACT_DTYPE, _IMPACT_POINTFIELDS = _layout(IMPACT_FIELDS)


def ns_to_time(ns: int) -> Time:
    return Time(sec=int(ns // 1_000_000_000), nanosec=int(ns % 1_000_000_000))


def time_to_ns(t: Time) -> int:
    return int(t.sec) * 1_000_000_000 + int(t.nanosec)


def sample_offset_ns(k: int, rate: Fraction) -> int:
    """k / rate in integer nanoseconds, rounded half up (exact rational arithmetic)."""
    num = 2 * k * 1_000_000_000 * rate.denominator + rate.numerator
    return num // (2 * rate.numerator)


def table_message(stamp_ns: int, frame_id: str, rows: np.ndarray,
                  fields: list[PointField]) -> PointCloud2:
    msg = PointCloud2()
    msg.header.stamp = ns_to_time(stamp_ns)
    msg.header.frame_id = frame_id
    msg.height = 1
    msg.width = int(rows.shape[0])
    msg.fields = fields
    msg.is_bigendian = False
    msg.point_step = rows.dtype.itemsize
    msg.row_step = msg.point_step * msg.width
    msg.data = rows.tobytes()
    msg.is_dense = True
    return msg


def block_message(stamp_ns: int, frame_id: str, housing: np.ndarray, shaft: np.ndarray,
                  n_lz: np.ndarray, clipped: np.ndarray) -> PointCloud2:
    rows = np.empty(housing.shape[0], dtype=BLOCK_DTYPE)
    rows["housing_accel"] = housing
    rows["shaft_accel"] = shaft
    rows["n_lz"] = n_lz
    rows["clipped"] = clipped
    return table_message(stamp_ns, frame_id, rows, _BLOCK_POINTFIELDS)


def impact_message(stamp_ns: int, frame_id: str, ball: int, force: float, x_cmax: float,
                   velocity: float, duration: float) -> PointCloud2:
    rows = np.empty(1, dtype=IMPACT_DTYPE)
    rows[0] = (ball, force, x_cmax, velocity, duration)
    return table_message(stamp_ns, frame_id, rows, _IMPACT_POINTFIELDS)


def decode_table(msg: PointCloud2) -> np.ndarray:
    """The rows of a PointCloud2 table as a numpy structured array (no copy)."""
    dtype = np.dtype({"names": [f.name for f in msg.fields],
                      "formats": [_NP[f.datatype] for f in msg.fields],
                      "offsets": [f.offset for f in msg.fields],
                      "itemsize": msg.point_step})
    return np.frombuffer(bytes(msg.data), dtype=dtype, count=msg.width)


def stream_info(rate: Fraction, origin_ns: int, segment: int, block_samples: int,
                frame_id: str, extra: dict) -> str:
    """JSON text of the latched stream description (docs/interfaces.md)."""
    return json.dumps({
        "sample_rate_hz": float(rate),
        "sample_rate_exact": f"{rate.numerator}/{rate.denominator}",
        "segment": segment,
        "segment_origin_ns": origin_ns,
        "stamp_rule": "stamp of sample k of a segment = segment_origin_ns + round(k / rate * 1e9)",
        "max_block_samples": block_samples,
        "frame_id": frame_id,
        "channels": {name: {"dtype": code, "unit": unit} for name, code, unit in BLOCK_FIELDS},
        "impact_fields": {name: {"dtype": code, "unit": unit}
                          for name, code, unit in IMPACT_FIELDS},
        **extra,
    }, sort_keys=True)
