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


def pytest_sessionfinish(session, exitstatus):
    """No test leaves a process behind: a child of this run still alive at the end (a node
    that did not stop holds a core, and the next benchmark measures a busy machine) is
    killed and named."""
    import signal

    if not os.path.isdir("/proc"):
        return
    me = os.getpid()
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/stat") as f:
                state, ppid = f.read().rsplit(")", 1)[1].split()[:2]
            with open(f"/proc/{entry}/cmdline", "rb") as f:
                cmd = f.read().replace(b"\0", b" ").decode(errors="replace").strip()
        except (OSError, ValueError):
            continue
        # multiprocessing's own helpers (Dask's clusters start them) end with this process
        helper = "from multiprocessing." in cmd
        if int(ppid) == me and state != "Z" and not helper:
            try:
                os.kill(int(entry), signal.SIGKILL)
            except OSError:
                continue
            print(f"\ntests/conftest.py: killed process {entry} left running: {cmd[:200]}")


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
