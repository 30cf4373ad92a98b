"""Shared test settings: ROS traffic stays on this machine, in a domain of its own."""

import os

os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
# unique to this test run (Fast DDS accepts 0..232); override with ROS_DOMAIN_ID=...
os.environ.setdefault("ROS_DOMAIN_ID", str(100 + os.getpid() % 100))


def pytest_collection_modifyitems(config, items):
    """Every test under tests/ros starts ROS processes: mark it `ros` (`pytest -m "not ros"`
    runs the rest)."""
    import pytest

    for item in items:
        if "/tests/ros/" in str(item.path).replace("\\", "/"):
            item.add_marker(pytest.mark.ros)
