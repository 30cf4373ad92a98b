"""No fresh pages per chunk (issue 27, item 3): the second simulator of a process runs on
recycled memory like the first (bearing_sim_ros/_allocator.py sets glibc's thresholds)."""

import os
import subprocess
import sys

import pytest

from bearing_sim_ros import _allocator

CHILD = """
import gc, resource
from bearing_sim_ros.physics.simulator import Simulator
from bearing_sim_ros.physics.parameters import ModelParameters
faults = []
for _ in range(3):
    sim = Simulator(ModelParameters(), record="accel")
    sim.advance(0.05)
    sim.tables
    f0 = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
    for _ in range(20):
        sim.advance(0.05)
    faults.append(resource.getrusage(resource.RUSAGE_SELF).ru_minflt - f0)
    del sim
    gc.collect()
print(*faults)
"""


@pytest.mark.skipif(_allocator._glibc() is None, reason="the thresholds are glibc's")
def test_every_simulator_of_a_process_steps_on_recycled_pages():
    """Also in a Dask worker's environment (its nanny sets a 64 kB trim threshold)."""
    env = {**os.environ, "MALLOC_TRIM_THRESHOLD_": "65536"}
    env.pop("BEARING_SIM_MALLOC", None)
    out = subprocess.run([sys.executable, "-c", CHILD], check=True, capture_output=True,
                         text=True, env=env).stdout.split()
    faults = [int(v) for v in out]
    # 20 chunks of 100,000 steps write 2 x 800 kB of accelerations each: on fresh pages that
    # is about 400 faults a chunk (8,000 in all); recycled, a few hundred in all
    assert max(faults) < 1000, faults


def test_bearing_sim_malloc_default_leaves_the_allocator_alone(monkeypatch):
    monkeypatch.setitem(_allocator._state, "configured", None)
    monkeypatch.setenv("BEARING_SIM_MALLOC", "default")
    assert _allocator.configure() is False
