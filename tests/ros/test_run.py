"""`bearing-sim run` (what `make run` does): node + recorder, then a summary; and the nodes' life
cycle (ros/runner.py)."""

import textwrap

from bearing_sim_ros.cli import main


def test_run_records_and_summarizes(tmp_path, capsys):
    out = tmp_path / "first_run"
    assert main(["run", "--duration", "2", "--out", str(out), "--set", "daq_rate=25600"]) == 0
    text = capsys.readouterr().out
    assert "DAQ 25600 Hz" in text and " 0 gaps" in text and "x BPFO" in text
    assert (out / "metadata.yaml").is_file()


def test_run_rejects_bad_parameters_before_starting(tmp_path, capsys):
    assert main(["run", "--duration", "1", "--out", str(tmp_path / "x"),
                 "--set", "radial_load=-3"]) == 2
    assert "radial_load" in capsys.readouterr().err
    assert not (tmp_path / "x").exists()


HANGING = """
import time
from rclpy.node import Node
from bearing_sim_ros.ros import runner

class Stuck(Node):
    def destroy_node(self):  # as Fast DDS's participant deletion can spin (runner.py)
        time.sleep(600)

runner.SHUTDOWN_GRACE = 1.0
raise SystemExit(runner.run("stuck", lambda: Stuck("stuck"), [], done=lambda n: True))
"""


def test_a_hung_middleware_shutdown_ends_the_process_with_status_1():
    # the node is closed (its bag, if any, is complete) before the destruction starts; a
    # destruction that never returns ends the process after SHUTDOWN_GRACE, not never
    import subprocess
    import sys

    out = subprocess.run([sys.executable, "-c", HANGING], capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 1, out.stderr
    assert "Timeout" in out.stderr and "destroy_node" in out.stderr


HANGING_CLOSE = textwrap.dedent("""
    import os, signal, sys, threading, time
    from rclpy.node import Node
    from bearing_sim_ros.ros.runner import run

    def close(node):
        print("closing", flush=True)
        time.sleep(60)  # a live server's stop that never returns
        return 0

    threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGTERM)).start()
    sys.exit(run("hangs", lambda: Node("hangs_on_close"), None, close=close,
                 close_grace={grace}))
""")


def _close_with_grace(grace):
    import subprocess
    import sys
    import time

    t0 = time.monotonic()
    p = subprocess.run([sys.executable, "-c", HANGING_CLOSE.format(grace=grace)],
                       capture_output=True, text=True, timeout=120)
    return p, time.monotonic() - t0


def test_a_close_that_hangs_ends_with_1_and_the_stacks_after_the_grace():
    """close_grace 1 s: the process exits 1 (a failure while running) within the grace and
    the start-up (well under the close's 60 s), the hanging close's line in the stacks."""
    p, took = _close_with_grace(1.0)
    assert "closing" in p.stdout
    assert p.returncode == 1, p.stderr
    assert took < 30.0
    assert "in close" in p.stderr and "Timeout" in p.stderr


def test_a_close_within_the_grace_is_not_cut():
    """The same node with a close of 0.2 s and a grace of 10 s exits 0."""
    import subprocess
    import sys

    quick = HANGING_CLOSE.replace("time.sleep(60)", "time.sleep(0.2)")
    p = subprocess.run([sys.executable, "-c", quick.format(grace=10.0)],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr


def test_run_kills_a_process_that_does_not_stop_and_says_so():
    """cli/run.stopped: a process still running after the timeout is killed, and the
    stderr handed back says so (run then reports it: the recorder's as a failure, the
    node's, after the bag is closed, as a warning)."""
    import subprocess
    import sys

    from bearing_sim_ros.cli.run import stopped

    p = subprocess.Popen([sys.executable, "-c", "import sys, time; print('up', file=sys.stderr,"
                          " flush=True); time.sleep(60)"], stderr=subprocess.PIPE, text=True)
    err = stopped(p, 2.0)
    assert p.returncode < 0 and "up" in err and "did not stop within 2 s: killed" in err


def test_run_with_foxglove_serves_the_stream_until_ctrl_c_and_records_the_layouts_topics(
        tmp_path):
    """`bearing-sim run --foxglove PORT` with no --duration: a Foxglove client (tests/live/
    client) sees the stream while it runs, until Ctrl-C (the terminal's SIGINT to the whole
    process group); then the bag's summary, exit 0, and the recorder's bag holds the preview
    and spectra topics the layout draws (issue 28, items 1 and 5)."""
    import json
    import os
    import signal
    import socket
    import subprocess
    import sys
    import time
    from pathlib import Path

    import pytest

    pytest.importorskip("foxglove")
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "live"))
    from probe import Probe, available, free_port

    if available():
        pytest.skip(available())
    port = free_port()
    out = tmp_path / "live"
    proc = subprocess.Popen([sys.executable, "-m", "bearing_sim_ros.cli", "run", "--out",
                             str(out), "--foxglove", str(port), "--set", "daq_rate=12000",
                             "--set", "spectrum_period=0.5", "--set", "preview_rate=200"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True,
                            # a terminal's default: Python leaves SIGINT ignored if the
                            # test runs where it is (a background job of a shell)
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    probe = None
    try:
        deadline = time.monotonic() + 90
        while True:  # the node listens, samples flow into the recorder's file
            try:
                socket.create_connection(("127.0.0.1", port), timeout=1).close()
                first = out / f"{out.name}_0.mcap"
                if first.exists() and first.stat().st_size > 200_000:
                    break
            except OSError:
                pass
            assert proc.poll() is None and time.monotonic() < deadline
            time.sleep(0.2)
        probe = Probe(f"ws://127.0.0.1:{port}")
        probe.wait(lambda: probe.of("advertise"), 20, "channels")
        probe.send(cmd="subscribe", topics=["/bearing_sim/stream_info",
                                            "/bearing_sim/envelope_spectrum"])
        probe.wait(lambda: probe.messages("/bearing_sim/envelope_spectrum"), 20, "a spectrum")
        info = probe.messages("/bearing_sim/stream_info")[-1]["data"]["info"]
        assert info["sample_rate_hz"] == 12000.0
        time.sleep(1.0)
        os.killpg(proc.pid, signal.SIGINT)
        stdout, stderr = proc.communicate(timeout=120)
    finally:
        if probe is not None:
            probe.kill()
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    assert proc.returncode == 0, stderr
    assert f"connect to ws://localhost:{port}" in stdout
    assert "until Ctrl-C" in stdout and "stopped after" in stdout and " 0 gaps" in stdout
    from bearing_sim_ros.bag.reader import iter_messages

    topics = {t for t, _ in iter_messages(out)}
    assert {"/bearing_sim/spectrum", "/bearing_sim/envelope_spectrum",
            "/bearing_sim/preview/accel", "/bearing_sim/accel"} <= topics
    meta = json.dumps(__import__("yaml").safe_load((out / "metadata.yaml").read_text()))
    assert "geometry_msgs/msg/PolygonStamped" in meta


def test_run_refuses_a_bad_foxglove_port(capsys):
    import pytest

    with pytest.raises(SystemExit) as e:
        main(["run", "--foxglove", "70000"])
    assert e.value.code == 2 and "--foxglove '70000'" in capsys.readouterr().err
