"""Shared test settings: ROS traffic stays on this machine, in a domain of its own."""

import os

import pytest

os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
# unique to this test run (Fast DDS accepts 0..232); override with ROS_DOMAIN_ID=...
os.environ.setdefault("ROS_DOMAIN_ID", str(100 + os.getpid() % 100))


def pytest_collection_modifyitems(config, items):
    """Every test under tests/ros starts ROS processes: mark it `ros` (`pytest -m "not ros"`
    runs the rest)."""
    for item in items:
        if "/tests/ros/" in str(item.path).replace("\\", "/"):
            item.add_marker(pytest.mark.ros)


class _Filling:
    """A file whose writes fail with ENOSPC once ``budget["left"]`` bytes are used up."""

    def __init__(self, fh, budget):
        self.fh, self.budget = fh, budget

    def write(self, b):
        import errno

        if self.budget["left"] - len(b) < 0:
            raise OSError(errno.ENOSPC, "No space left on device")
        self.budget["left"] -= len(b)
        return self.fh.write(b)

    def __getattr__(self, name):
        return getattr(self.fh, name)


@pytest.fixture
def full_disk(monkeypatch):
    """fill(module, nbytes): the module's open() gives files on a disk that is full after
    nbytes (undo with monkeypatch.undo())."""
    import builtins

    def fill(module, nbytes):
        budget = {"left": nbytes}
        monkeypatch.setattr(module, "open",
                            lambda p, m: _Filling(builtins.open(p, m), budget), raising=False)

    return fill
