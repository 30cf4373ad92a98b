"""Our CDR encoding deserializes with rclpy (Fast CDR) to the node's own messages."""

import numpy as np
from rclpy.serialization import deserialize_message, serialize_message
from sensor_msgs.msg import PointCloud2
from std_msgs.msg import String

from bearing_sim_ros.bag import cdr
from bearing_sim_ros.offline.record import encode_table
from bearing_sim_ros.ros.messages import decode_table, table_message
from bearing_sim_ros.stream.contract import BLOCK_DTYPE
from bearing_sim_ros.stream.tables import Table


def test_pointcloud2_matches_rclpy():
    rows = np.zeros(5, dtype=BLOCK_DTYPE)
    rows["housing_accel"] = [1.5, -2.0, 3.25, 0.0, 7.0]
    rows["n_lz"] = [1, 2, 2, 3, 1]
    stamp = 1_797_182_293_384_137_110
    ours = deserialize_message(encode_table(Table(stamp, rows), "bearing_housing"), PointCloud2)
    ref = table_message(stamp, "bearing_housing", rows)
    assert ours == ref
    np.testing.assert_array_equal(decode_table(ours), rows)
    # and rclpy's bytes decode with ours (its padding bytes are not zeroed, so compare content)
    _, frame, back = cdr.decode_pointcloud2(serialize_message(ref))
    assert frame == "bearing_housing"
    np.testing.assert_array_equal(back, rows)


def test_string_matches_rclpy():
    text = '{"sample_rate_hz": 51200.0}'
    assert cdr.encode_string(text) == serialize_message(String(data=text))


def test_vector3_stamped_matches_rclpy():
    from geometry_msgs.msg import Vector3Stamped

    from bearing_sim_ros.ros.messages import vector3_message
    from bearing_sim_ros.stream.preview import PREVIEW_DTYPE

    row = np.array([(1.5, -2.25, 3.0)], dtype=PREVIEW_DTYPE)[0]
    stamp = 1_797_182_293_384_137_110
    ours = deserialize_message(cdr.encode_vector3_stamped(
        stamp // 10**9, stamp % 10**9, "bearing_housing", 1.5, -2.25, 3.0), Vector3Stamped)
    assert ours == vector3_message(stamp, "bearing_housing", row)


def test_polygon_stamped_matches_rclpy():
    """The spectra topics (monitor/live_view.py): our CDR is rclpy's, byte for byte."""
    from geometry_msgs.msg import Point32, PolygonStamped
    from rclpy.serialization import serialize_message

    from bearing_sim_ros.monitor.live_view import POINT_DTYPE
    from bearing_sim_ros.ros.messages import ns_to_time

    def polygon_message(stamp_ns, frame_id, rows):  # rclpy's own message of the table
        msg = PolygonStamped()
        msg.header.stamp = ns_to_time(stamp_ns)
        msg.header.frame_id = frame_id
        msg.polygon.points = [Point32(x=float(x), y=float(y), z=float(z))
                              for x, y, z in rows.tolist()]
        return msg

    rows = np.array([(12.5, 0.25, 0.0), (107.36, 1.5e-3, 3.0), (0.0, -1.0, 5.0)],
                    dtype=POINT_DTYPE)
    stamp = 1_797_182_293_384_137_110
    ours = cdr.encode_polygon_stamped(stamp // 10**9, stamp % 10**9, "bearing_housing", rows)
    ref = polygon_message(stamp, "bearing_housing", rows)
    assert ours == serialize_message(ref)
    empty = cdr.encode_polygon_stamped(1, 2, "f", rows[:0])
    assert empty == serialize_message(polygon_message(1_000_000_002, "f", rows[:0]))
