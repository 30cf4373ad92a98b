"""`bearing-sim run` (what `make run` does): node + recorder, then a summary; and the nodes' life
cycle (ros/runner.py)."""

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
