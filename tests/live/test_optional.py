"""The Foxglove SDK is optional (issue 28): without it the node, the offline commands and
`bearing-sim run` import and the stream is built; only foxglove_port asks for it."""

import subprocess
import sys

WITHOUT = """
import sys
sys.modules["foxglove"] = None  # as if foxglove-sdk were not installed
import bearing_sim_ros.ros.node, bearing_sim_ros.ros.fleet_node, bearing_sim_ros.cli.run
import bearing_sim_ros.offline.record, bearing_sim_ros.live.schemas
from bearing_sim_ros.errors import LiveServerError
from bearing_sim_ros.live.server import sdk
try:
    sdk()
except LiveServerError as e:
    print(e)
"""


def test_everything_but_the_server_works_without_the_sdk():
    out = subprocess.run([sys.executable, "-c", WITHOUT], capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 0, out.stderr
    assert "pip install 'bearing_sim_ros[live]'" in out.stdout
