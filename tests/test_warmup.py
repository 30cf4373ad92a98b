"""`bearing-sim warmup` (issue 27, item 5): in parallel processes, into one cache, every
kernel a scenario's stream, simulator and DAQ call, so that none compiles afterwards."""

import os
import subprocess
import sys
import textwrap

from bearing_sim_ros.cli import main

#: a child with an empty cache: warmup, then every scenario file's stream at the DAQ's three
#: kinds of tap and every method's simulator, counting numba's compilations after warmup
_CHILD = textwrap.dedent("""
    import dataclasses, glob, sys
    from bearing_sim_ros.cli import main
    assert main(["warmup", "--jobs", "2"]) == 0
    from numba.core import event
    compiled = []
    class Count(event.Listener):
        def on_start(self, e):
            pass
        def on_end(self, e):
            compiled.append(e.data["dispatcher"].py_func.__qualname__)
    event.register("numba:compile", Count())
    from bearing_sim_ros.config.scenario import load_scenario
    from bearing_sim_ros.physics.simulator import METHODS, Simulator
    from bearing_sim_ros.stream.sample_stream import SampleStream
    for f in sorted(glob.glob(sys.argv[1] + "/*.yaml")):
        sc = load_scenario([f])
        for rate in (12000.0, 51200.0, 2e6):
            st = SampleStream(sc.model, dataclasses.replace(sc.daq, daq_rate=rate))
            st.warm()
            st.step(int(round(0.005 / sc.model.dt)))
        for method in METHODS:
            Simulator(sc.model, method=method, record="all").advance(0.001)
    print("compiled after warmup:", sorted(set(compiled)))
""")


def test_warmup_compiles_every_kernel_the_scenarios_call(tmp_path):
    config = os.path.join(os.path.dirname(__file__), "..", "config")
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "cache")}
    out = subprocess.run([sys.executable, "-c", _CHILD, config], env=env, timeout=600,
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stderr[-3000:]
    assert "compiled after warmup: []" in out.stdout, out.stdout
    assert "2 at a time" in out.stdout


def test_warmup_refuses_no_jobs(capsys):
    assert main(["warmup", "--jobs", "0"]) == 2
    err = capsys.readouterr().err
    assert "--jobs" in err and "1 or more" in err
