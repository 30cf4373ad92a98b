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


def _field_by_field(sec, nsec, frame, height, width, fields, big, step, row_step, data, dense):
    """PointCloud2 CDR written number by number (the encoder's own helpers, no template)."""
    b = cdr._Buffer()
    b.i32(sec)
    b.u32(nsec)
    b.string(frame)
    b.u32(height)
    b.u32(width)
    b.u32(len(fields))
    for name, offset, datatype, count in fields:
        b.string(name)
        b.u32(offset)
        b.u8(datatype)
        b.u32(count)
    b.u8(int(big))
    b.u32(step)
    b.u32(row_step)
    b.u32(len(data))
    b.raw(data)
    b.u8(int(dense))
    return b.bytes()


def test_pointcloud2_template_gives_the_field_by_field_bytes():
    """The encoder fills a cached head per frame id and fields: the same bytes as writing
    every number, for frame ids of every length mod 4 (the alignment after them) and both
    tables, one after the other (the cache must not carry one message's numbers over)."""
    for frame in ("", "a", "ab", "abc", "bearing_housing"):
        for dtype, n, sec in ((BLOCK_DTYPE, 9, 5), (IMPACT_DTYPE, 2, -3), (BLOCK_DTYPE, 0, 7)):
            rows = np.arange(n * dtype.itemsize, dtype=np.uint8).view(dtype)
            args = (sec, 999_999_999 - n, frame, 1, n, point_fields(dtype), False,
                    dtype.itemsize, dtype.itemsize * n)
            assert cdr.encode_pointcloud2(*args, rows, n % 2 == 0) == _field_by_field(
                *args, rows.tobytes(), n % 2 == 0)
