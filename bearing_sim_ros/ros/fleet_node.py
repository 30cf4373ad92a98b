"""The ``bearing_fleet`` node: many virtual bearings in one process (a plant has many
sensors).

    bearing_fleet_node --ros-args -p fleet_file:=config/fleets/example.yaml

Each bearing of the fleet file (config/fleet.py) is a full bearing_sim scenario and gets the
bearing_sim node's topics under its name: ``/<name>/bearing_sim/accel``, ``.../impacts``,
``.../stream_info``, and the commands ``.../speed_rpm_cmd``, ``.../radial_load_cmd`` (a
change takes effect at the sample of its arrival, as in the single node). One timer paces
every bearing to the node's clock in real time; /diagnostics carries a status per bearing.
Each bearing's stream is the one the same scenario gives alone (tested). Not offered here:
the single node's SetParameters, pause and reset (run a bearing_sim node for those). With
foxglove_port > 0 a Foxglove server (ros/live.py) shows every bearing's channels under its
name and sets each bearing's model parameters (``/<name>/bearing_sim.<parameter>``, validated
and brought in as its command topics are); no pause or reset there either.
"""

from __future__ import annotations

import sys
from typing import Any

from diagnostic_msgs.msg import DiagnosticArray
from rclpy.node import Node

from ..config.fleet import load_fleet
from ..config.settings import FleetSettings
from ..errors import ConfigFileError
from ..stream import contract
from . import params
from .channel import StreamChannel
from .live import FleetParameters, NodeThreadCalls, start_server, status_dict
from .runner import CLOSE_GRACE, run

NODE_NAME = "bearing_fleet"


class FleetNode(Node):
    def __init__(self, **kwargs: Any) -> None:
        super().__init__(NODE_NAME, **kwargs)
        self.settings: FleetSettings = params.declare_settings(self, FleetSettings)
        self.executor_kind = self.settings.executor  # ros/runner.py spins the node in it
        if not self.settings.fleet_file:
            raise ConfigFileError("fleet_file is required: -p fleet_file:=FILE (the bearings; "
                                  "config/fleets/example.yaml)")
        self.members = load_fleet(self.settings.fleet_file)
        self.live_settings = self.settings
        self.calls = NodeThreadCalls()  # the Foxglove server's requests, run at each tick
        self.live = None
        host = FleetParameters([], self.calls)  # the bearings come in below
        if self.settings.foxglove_port:
            self.live = start_server(self, host)
        self.channels = [StreamChannel(self, m.scenario, m.fqn, live=self.live.bearing(
            m.fqn, m.scenario.node.frame_id) if self.live else None) for m in self.members]
        host.channels = {ch.fqn: ch for ch in self.channels}
        c = contract
        self._pub_diag = self.create_publisher(DiagnosticArray, c.DIAGNOSTICS.relative,
                                               c.DIAGNOSTICS.qos.depth)
        period = min(ch.node_params.chunk_period for ch in self.channels)
        self._timer = self.create_timer(period, self._tick)
        self._diag_timer = self.create_timer(self.settings.diagnostics_period,
                                             self._publish_diagnostics)
        self.get_logger().info(
            f"bearing_fleet: {len(self.channels)} bearings ("
            + ", ".join(f"{m.name} {float(ch.rate):g} Hz" for m, ch in
                        zip(self.members, self.channels)) + f"), timer {period * 1e3:g} ms")
        # every stream starts now, when all are built and logged (rclpy's first log line,
        # its /rosout publisher, alone took tens of ms)
        for ch in self.channels:
            ch.start_now()
            ch.publish_info()

    def _tick(self) -> None:
        self.calls.run_pending()
        for ch in self.channels:
            ch.catch_up()

    def _publish_diagnostics(self) -> None:
        arr = DiagnosticArray(status=[ch.status(f"{self.get_name()}: {m.name}")
                                      for m, ch in zip(self.members, self.channels)])
        now = self.get_clock().now()
        arr.header.stamp = now.to_msg()
        self._pub_diag.publish(arr)
        if self.live is not None:
            self.live.publish_diagnostics(now.nanoseconds, [status_dict(s) for s in arr.status])

    def close(self) -> None:
        for ch in self.channels:
            ch.views.close()
        if self.live is not None:
            self.live.stop()


def _close(node: FleetNode) -> int:
    total = sum(ch.stats["samples"] for ch in node.channels)
    node.get_logger().info(f"stopping: {total} samples published by {len(node.channels)} "
                           "bearings")
    node.close()
    return 0


def main(args: list[str] | None = None) -> int:
    """Entry point of ``bearing_fleet_node``; exits 2 with a message on a bad fleet file."""
    return run("bearing_fleet_node", FleetNode, args, close=_close, close_grace=CLOSE_GRACE)


if __name__ == "__main__":
    sys.exit(main())
