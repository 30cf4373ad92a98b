"""The ROS 2 nodes (the only modules that import rclpy): bearing_sim (node), the recorder,
the monitor; parameter declaration from the specs, message conversion, the node runner."""

__all__ = ["messages", "monitor_node", "node", "params", "recorder_node", "runner"]
