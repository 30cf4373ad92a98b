"""PointField layout of a table dtype, without importing ROS message classes."""

from __future__ import annotations

import numpy as np

#: sensor_msgs/PointField datatype codes
INT8, UINT8, INT16, UINT16, INT32, UINT32, FLOAT32, FLOAT64 = range(1, 9)
_CODES = {"|i1": INT8, "|u1": UINT8, "<i2": INT16, "<u2": UINT16, "<i4": INT32, "<u4": UINT32,
          "<f4": FLOAT32, "<f8": FLOAT64}
_DTYPES = {v: k for k, v in _CODES.items()}


def point_fields(dtype: np.dtype) -> list[tuple[str, int, int, int]]:
    """(name, offset, datatype, count) of every column of a table dtype."""
    return [(n, dtype.fields[n][1], _CODES[dtype.fields[n][0].str], 1) for n in dtype.names]


def table_dtype(fields: list[tuple[str, int, int, int]], point_step: int) -> np.dtype:
    """The numpy dtype of a PointCloud2 table from its fields."""
    return np.dtype({"names": [f[0] for f in fields], "formats": [_DTYPES[f[2]] for f in fields],
                     "offsets": [f[1] for f in fields], "itemsize": point_step})
