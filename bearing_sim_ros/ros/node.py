"""The ``bearing_sim`` node: the simulator, paced to the node's clock, behind a virtual DAQ.

    bearing_sim_node --ros-args --params-file config/default.yaml -p daq_rate:=2000000.0

Publishes (relative to the node's namespace and name, /bearing_sim/...):
  ~/accel        sensor_msgs/PointCloud2  blocks of DAQ samples: housing_accel, shaft_accel
                                          (float32, m/s^2), n_lz, clipped (uint8)
  ~/impacts      sensor_msgs/PointCloud2  one row per ball/trailing-edge impact, stamped at
                                          the impact (ball, force N, x_cmax m, velocity m/s,
                                          duration s)
  ~/stream_info  std_msgs/String (latched) JSON: exact sample rate, channels, units, the
                                          stamp rule of the current segment
  /diagnostics   diagnostic_msgs/DiagnosticArray, 1 Hz: real-time factor, lag, overruns,
                                          the gaps of lag_policy 'skip', ...
  /clock         rosgraph_msgs/Clock     only in time_mode 'fast'
Subscribes: ~/speed_rpm_cmd, ~/radial_load_cmd (std_msgs/Float64) for hardware in the loop.
Services: ~/pause (std_srvs/SetBool: true pauses, false resumes), ~/reset (std_srvs/Trigger).
With spectrum_period > 0 also ~/spectrum and ~/envelope_spectrum (geometry_msgs/PolygonStamped);
with foxglove_port > 0 a Foxglove WebSocket server (ros/live.py, live/server.py) shows the
stream, its spectra and the monitor's report and sets the parameters and pause/reset.
docs/interfaces.md has the details and a consumer example.
"""

from __future__ import annotations

import sys
from typing import Any

from diagnostic_msgs.msg import DiagnosticArray
from rcl_interfaces.msg import SetParametersResult
from rclpy.node import Node
from rclpy.parameter import Parameter
from std_srvs.srv import SetBool, Trigger

from ..config.scenario import all_entries
from ..config.settings import READ_ONLY
from ..live.schemas import SET_BOOL_REQUEST, TRIGGER_REQUEST
from ..physics.parameters import describe_faults
from ..stream import contract
from . import params
from .channel import StreamChannel
from .live import NodeParameters, NodeThreadCalls, native, start_server, status_dict
from .runner import CLOSE_GRACE, run

NODE_NAME = contract.NODE_NAME


class BearingSimNode(Node):
    """Runs the model chunk by chunk; see the module docstring for the interface."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(NODE_NAME, **kwargs)
        scenario = params.declare_scenario(self)
        self.live_settings = scenario.node
        self.calls = NodeThreadCalls()  # the Foxglove server's requests, run at each tick
        self.live = live_bearing = None
        if scenario.node.foxglove_port:
            names = [e.name for _, e in all_entries()]
            self.live = start_server(self, NodeParameters(self, names, self.calls),
                                     self._live_services())
            live_bearing = self.live.bearing(self.get_fully_qualified_name(),
                                             scenario.node.frame_id)
        self.channel = StreamChannel(self, scenario, clock=True, on_command=self._command,
                                     live=live_bearing)
        self.stream = self.channel.stream
        self.rate = self.channel.rate
        self.node_params = scenario.node
        self.executor_kind = scenario.node.executor  # ros/runner.py spins the node in it
        self._paused = False
        c = contract
        self._pub_diag = self.create_publisher(DiagnosticArray, c.DIAGNOSTICS.relative,
                                               c.DIAGNOSTICS.qos.depth)
        self.create_service(SetBool, c.PAUSE_SERVICE, self._on_pause)
        self.create_service(Trigger, c.RESET_SERVICE, self._on_reset)
        self.add_on_set_parameters_callback(self._on_parameters)
        self.add_post_set_parameters_callback(self._after_parameters)

        np_ = self.node_params
        period = 0.001 if self.channel.fast else np_.chunk_period
        self._timer = self.create_timer(period, self._tick)
        self._diag_timer = self.create_timer(1.0, self._publish_diagnostics)
        m = self.model_params
        self.get_logger().info(
            f"bearing_sim: {m.speed_rpm:g} rpm, {m.radial_load:g}"
            f" N, faults: {describe_faults(m)}, DAQ "
            f"{float(self.rate):g} Hz, chunks of {np_.chunk_period * 1e3:g} ms, "
            f"{'fast (simulated time, /clock)' if self.channel.fast else 'real time'}")
        # the stream starts now, not when its simulator was built: that, the kernels' loading
        # and rclpy's first log line (its /rosout publisher) took 0.1-0.5 s
        self.channel.start_now()
        self.channel.publish_info()

    @property
    def model_params(self):
        return self.channel.model_params

    @property
    def _stats(self) -> dict:
        return self.channel.stats

    # -- the loop -------------------------------------------------------------
    def _tick(self) -> None:
        self.calls.run_pending()
        if not self._paused:
            self.channel.catch_up()

    # -- parameters -----------------------------------------------------------
    def _on_parameters(self, changes: list[Parameter]) -> SetParametersResult:
        updates = {}
        for p in changes:
            if p.name in READ_ONLY:
                return SetParametersResult(successful=False,
                                           reason=f"{p.name}: {READ_ONLY[p.name]}")
            updates[p.name] = p.value
        model_names = set(self.model_params.to_flat())
        other = [n for n in updates if n not in model_names]
        if other:
            return SetParametersResult(successful=False, reason=(
                f"{', '.join(other)}: cannot change while running (restart the node)"))
        reason = self.channel.propose(updates)
        if reason is not None:
            self.get_logger().warn(f"rejected parameter change: {reason}")
            return SetParametersResult(successful=False, reason=reason)
        return SetParametersResult(successful=True)

    def _after_parameters(self, changes: list[Parameter]) -> None:
        """A change is in (a ``*_cmd`` topic, SetParameters or Foxglove): it takes effect at
        the sample of now (StreamChannel.bring_in) instead of at the next chunk. Paused, it
        waits for the resume. Foxglove's clients are told."""
        if not self._paused:
            self.channel.bring_in()
        if self.live is not None:
            fqn = self.get_fully_qualified_name()
            self.live.parameters_changed({f"{fqn}.{p.name}": native(p.value) for p in changes})

    def _command(self, name: str, value: float) -> None:
        result = self.set_parameters([Parameter(name, Parameter.Type.DOUBLE, float(value))])[0]
        if not result.successful:
            self.get_logger().warn(f"~/{name}_cmd {value}: {result.reason}")

    # -- services -------------------------------------------------------------
    def _on_pause(self, req: SetBool.Request, res: SetBool.Response) -> SetBool.Response:
        if req.data and not self._paused:
            self._paused = True
            res.message = f"paused at simulated t = {self.stream.sim.time:.6f} s"
        elif not req.data and self._paused:
            self._paused = False
            self.channel.start_segment()
            res.message = f"resumed; stamps continue from now (segment {self.stream.segment})"
        else:
            res.message = "already " + ("paused" if self._paused else "running")
        res.success = True
        return res

    def _on_reset(self, req: Trigger.Request, res: Trigger.Response) -> Trigger.Response:
        self.channel.apply_pending()
        self.channel.start_segment(reset=True)
        res.success, res.message = True, f"reset: t = 0, segment {self.stream.segment}"
        return res

    def _live_services(self) -> list:
        """pause and reset for Foxglove: the ROS services' own handlers, on this thread."""
        fqn = self.get_fully_qualified_name()

        def pause(body: dict) -> dict:
            res = self.calls.call(lambda: self._on_pause(
                SetBool.Request(data=bool(body.get("data", True))), SetBool.Response()))
            return {"success": res.success, "message": res.message}

        def reset(body: dict) -> dict:  # noqa: ARG001
            res = self.calls.call(lambda: self._on_reset(Trigger.Request(),
                                                         Trigger.Response()))
            return {"success": res.success, "message": res.message}

        return [(f"{fqn}/pause", "std_srvs/srv/SetBool", SET_BOOL_REQUEST, pause),
                (f"{fqn}/reset", "std_srvs/srv/Trigger", TRIGGER_REQUEST, reset)]

    # -- diagnostics ----------------------------------------------------------
    def _publish_diagnostics(self) -> None:
        arr = DiagnosticArray(status=[self.channel.status(f"{self.get_name()}: simulator",
                                                          self._paused)])
        now = self.get_clock().now()
        arr.header.stamp = now.to_msg()
        self._pub_diag.publish(arr)
        if self.live is not None:
            self.live.publish_diagnostics(now.nanoseconds, [status_dict(s) for s in arr.status])

    def close(self) -> None:
        """The views' thread and the live server end with the node."""
        self.channel.views.close()
        if self.live is not None:
            self.live.stop()


def _close(node: BearingSimNode) -> int:
    node.get_logger().info(f"stopping: {node._stats['samples']} samples published")
    node.close()
    return 0


def main(args: list[str] | None = None) -> int:
    """Entry point of ``bearing_sim_node``; exits 1 with a message on bad parameters."""
    return run("bearing_sim_node", BearingSimNode, args, close=_close, close_grace=CLOSE_GRACE)


if __name__ == "__main__":
    sys.exit(main())
