"""The stream loads its compiled kernels before its clock runs (SampleStream.warm), and
that changes no sample."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from bearing_sim_ros.config.scenario import load_scenario
from bearing_sim_ros.stream.sample_stream import SampleStream

ROOT = Path(__file__).resolve().parents[2]

# a fresh interpreter (in this one earlier tests have loaded every kernel): after warm(),
# the first chunks must not call a numba dispatcher's compile-or-load on the stream's own
# thread (the table fill's threads load theirs when they start, beside it)
PROBE = """
import sys
import threading
import numba.core.dispatcher as d
from bearing_sim_ros.config.scenario import load_scenario
from bearing_sim_ros.stream.sample_stream import SampleStream
sc = load_scenario([sys.argv[1]], ["daq_rate=" + sys.argv[2], *sys.argv[3:]])
stream = SampleStream(sc.model, sc.daq, origin_ns=0)
stream.warm()
loaded = []
original = d.Dispatcher._compile_for_args
def record(self, *a, **k):
    if threading.current_thread() is threading.main_thread():
        loaded.append(self.py_func.__qualname__)
    return original(self, *a, **k)
d.Dispatcher._compile_for_args = record
for _ in range(5):
    stream.step(40000)
print(",".join(sorted(set(loaded))))
"""


@pytest.mark.parametrize("config,rate,extra", [
    ("config/default.yaml", "51200", ()),         # outer race, the fast path, two filter stages
    ("config/cwru_6205_ball.yaml", "12000", ()),  # a moving defect's windows, ball sizes, the
                                                  # transmission path, the sensor model
    ("config/cwru_6205_ball.yaml", "12000",  # the unloaded strike of each meeting's load,
     ("contact.impact_load=unloaded", "forcing.bearing_share=1",  # computed from Python
      "forcing.unbalance=1.52e-3")),
])
def test_after_warm_the_first_chunks_load_no_kernel(config, rate, extra):
    out = subprocess.run([sys.executable, "-c", PROBE, config, rate, *extra], cwd=ROOT, check=True,
                         capture_output=True, text=True, timeout=600)
    assert out.stdout.strip() == "", f"loaded in the first chunks: {out.stdout.strip()}"


def test_warm_changes_no_sample():
    sc = load_scenario([str(ROOT / "config/cwru_6205_inner_race.yaml")], ["daq_rate=12000"])
    runs = []
    for warm in (False, True):
        stream = SampleStream(sc.model, sc.daq, origin_ns=0)
        if warm:
            stream.warm()
            stream.step(0)
            stream.warm()  # again, between chunks
        rows = []
        for n in (30000, 1, 49999, 40000):
            blocks, impacts = stream.step(n)
            if warm:
                stream.warm()
            rows += [b.rows["housing_accel"] for b in blocks]
            rows += [i.rows["force"] for i in impacts]
        runs.append(np.concatenate(rows))
    assert runs[0].size > 500
    np.testing.assert_array_equal(runs[0], runs[1])
