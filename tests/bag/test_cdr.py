"""CDR encoder/decoder round trip (tests/ros checks the bytes against rclpy)."""

import numpy as np

from bearing_sim_ros.bag import cdr
from bearing_sim_ros.bag.pointfields import point_fields
from bearing_sim_ros.stream.contract import BLOCK_DTYPE, IMPACT_DTYPE


def test_pointcloud2_round_trip():
    for dtype, n in ((BLOCK_DTYPE, 7), (IMPACT_DTYPE, 1), (BLOCK_DTYPE, 0)):
        rows = np.zeros(n, dtype=dtype)
        for name in dtype.names:
            rows[name] = np.arange(n) + 1
        stamp = 1_797_182_293_384_137_110
        data = cdr.encode_pointcloud2(stamp // 10**9, stamp % 10**9, "frame_x", 1, n,
                                      point_fields(dtype), False, dtype.itemsize,
                                      dtype.itemsize * n, rows.tobytes(), True)
        got_stamp, frame, got = cdr.decode_pointcloud2(data)
        assert (got_stamp, frame) == (stamp, "frame_x")
        np.testing.assert_array_equal(got, rows)


def test_string_round_trip():
    for text in ("", "{\"a\": 1}", "ümlaut ok"):
        assert cdr.decode_string(cdr.encode_string(text)) == text
