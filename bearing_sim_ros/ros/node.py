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
  /diagnostics   diagnostic_msgs/DiagnosticArray, 1 Hz: real-time factor, lag, overruns, ...
  /clock         rosgraph_msgs/Clock     only in time_mode 'fast'
Subscribes: ~/speed_rpm_cmd, ~/radial_load_cmd (std_msgs/Float64) for hardware in the loop.
Services: ~/pause (std_srvs/SetBool: true pauses, false resumes), ~/reset (std_srvs/Trigger).
docs/interfaces.md has the details and a consumer example.
"""

from __future__ import annotations

import sys
import time
from fractions import Fraction
from typing import Any

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import Vector3Stamped
from rcl_interfaces.msg import SetParametersResult
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import (
    DurabilityPolicy,
    HistoryPolicy,
    QoSProfile,
    ReliabilityPolicy,
    qos_profile_sensor_data,
)
from rclpy.qos_overriding_options import QoSOverridingOptions
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import PointCloud2
from std_msgs.msg import Float64, String
from std_srvs.srv import SetBool, Trigger

from ..config.settings import READ_ONLY
from ..errors import BearingSimError
from ..physics.parameters import describe_faults
from ..stream import contract
from ..stream.sample_stream import SampleStream
from ..stream.tables import history_depth
from . import messages, params
from .runner import run

NODE_NAME = contract.NODE_NAME


class BearingSimNode(Node):
    """Runs the model chunk by chunk; see the module docstring for the interface."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(NODE_NAME, **kwargs)
        scenario = params.declare_scenario(self)
        self.model_params, self.daq_params, self.node_params = (
            scenario.model, scenario.daq, scenario.node)
        np_ = self.node_params
        self._fast = np_.time_mode == "fast"
        self.stream = SampleStream(self.model_params, self.daq_params,
                                   max_block_samples=np_.max_block_samples,
                                   origin_ns=0 if self._fast else self._now_ns(),
                                   preview_rate=np_.preview_rate)
        self.rate: Fraction = self.stream.rate
        # on an external /clock (use_sim_time) the time is 0 until the first message: the
        # stream starts at the first time the clock gives
        self._clock_started = self._fast or self._now_ns() > 0
        self._chunk_steps = max(1, int(round(np_.chunk_period / self.model_params.dt)))
        self._pending: dict[str, Any] = {}
        self._paused = False
        self._stats = {"samples": 0, "blocks": 0, "impacts": 0, "overruns": 0,
                       "max_lag": 0.0, "lag": 0.0, "busy": 0.0, "simulated": 0.0}

        depth = np_.qos_depth or history_depth(self.rate, np_.chunk_period,
                                               np_.max_block_samples)
        qos = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=depth,
                         reliability=ReliabilityPolicy.RELIABLE if np_.reliable
                         else qos_profile_sensor_data.reliability,
                         durability=DurabilityPolicy.VOLATILE)
        latched = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                             reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL)
        c = contract
        # rclpy's QoS overriding: -p qos_overrides./bearing_sim/accel.publisher.depth:=500 ...
        overridable = QoSOverridingOptions.with_default_policies()
        self._pub_accel = self.create_publisher(PointCloud2, c.ACCEL.relative, qos,
                                                qos_overriding_options=overridable)
        self._pub_impacts = self.create_publisher(
            PointCloud2, c.IMPACTS.relative,
            QoSProfile(depth=c.IMPACTS.qos.depth, reliability=qos.reliability),
            qos_overriding_options=overridable)
        self._pub_info = self.create_publisher(String, c.STREAM_INFO.relative, latched)
        self._pub_preview = [self.create_publisher(Vector3Stamped, spec.relative, spec.qos.depth)
                             for spec in c.PREVIEW] if np_.preview_rate > 0 else []
        self._pub_diag = self.create_publisher(DiagnosticArray, c.DIAGNOSTICS.relative,
                                               c.DIAGNOSTICS.qos.depth)
        self._pub_clock = (self.create_publisher(Clock, c.CLOCK_TOPIC.relative,
                                                 c.CLOCK_TOPIC.qos.depth)
                           if self._fast else None)
        self.create_subscription(Float64, c.SPEED_CMD.relative,
                                 lambda m: self._command("speed_rpm", m.data),
                                 c.SPEED_CMD.qos.depth)
        self.create_subscription(Float64, c.LOAD_CMD.relative,
                                 lambda m: self._command("radial_load", m.data),
                                 c.LOAD_CMD.qos.depth)
        self.create_service(SetBool, c.PAUSE_SERVICE, self._on_pause)
        self.create_service(Trigger, c.RESET_SERVICE, self._on_reset)
        self.add_on_set_parameters_callback(self._on_parameters)
        self.add_post_set_parameters_callback(self._after_parameters)

        self._publish_info()
        period = 0.001 if self._fast else np_.chunk_period
        self._timer = self.create_timer(period, self._tick)
        self._diag_timer = self.create_timer(1.0, self._publish_diagnostics)
        self._wall0 = time.monotonic()
        self.get_logger().info(
            f"bearing_sim: {self.model_params.speed_rpm:g} rpm, {self.model_params.radial_load:g}"
            f" N, faults: {describe_faults(self.model_params)}, DAQ "
            f"{float(self.rate):g} Hz, chunks of {np_.chunk_period * 1e3:g} ms, "
            f"{'fast (simulated time, /clock)' if self._fast else 'real time'}")

    # -- time -----------------------------------------------------------------
    def _now_ns(self) -> int:
        return self.get_clock().now().nanoseconds

    def _start_segment(self, reset: bool = False) -> None:
        """New stamp origin: the next DAQ sample is stamped now (its simulated time in fast
        mode)."""
        origin = int(round(self.stream.sim.time * 1e9)) if self._fast else self._now_ns()
        if reset:
            self.stream.reset(0 if self._fast else origin)
        else:
            self.stream.start_segment(origin)
        self._publish_info()

    def _publish_info(self) -> None:
        extra = {"scenario": self.node_params.scenario, "time_mode": self.node_params.time_mode}
        self._pub_info.publish(String(data=self.stream.info(self.node_params.frame_id, extra)))

    # -- the loop -------------------------------------------------------------
    def _tick(self, apply: bool = True) -> None:
        """Simulate and publish up to now; ``apply``: changes waiting are applied at the
        start of each chunk (False: the parameters in force run on, to apply a change at
        the step of now)."""
        if self._paused:
            return
        t0 = time.perf_counter()
        st = self.stream
        if not self._clock_started:
            now = self._now_ns()
            if now <= 0:
                return
            st.origin_ns = now  # nothing published yet: the first segment starts here
            self._clock_started = True
            self._publish_info()
        if self._fast:
            due = st.sim.step_index + self._chunk_steps
        else:
            elapsed = (self._now_ns() - st.origin_ns) * 1e-9
            due = st.seg_step0 + int(elapsed / self.model_params.dt) + st.lookahead_steps
        todo = due - st.sim.step_index
        if todo > 2 * self._chunk_steps:
            self._stats["overruns"] += 1
        while todo > 0:
            n = min(todo, self._chunk_steps)
            self._run_chunk(n, apply)
            todo -= n
        busy = time.perf_counter() - t0
        self._stats["busy"] += busy
        if not self._fast:
            published = st.published_time()
            now_sim = st.seg_t_sim + (self._now_ns() - st.origin_ns) * 1e-9
            lag = max(0.0, now_sim - published)
            self._stats["lag"] = lag
            if lag > self._stats["max_lag"]:
                self._stats["max_lag"] = lag
                if lag > 2 * self.node_params.chunk_period:
                    self.get_logger().warn(
                        f"behind the clock by {lag * 1e3:.1f} ms; catching up, no sample dropped")

    def _run_chunk(self, n: int, apply: bool = True) -> None:
        if apply:
            self._apply_pending()
        before = self.stream.sim.nonfinite_steps
        blocks, impacts = self.stream.step(n)
        if self.stream.sim.nonfinite_steps != before:
            self.get_logger().error(
                f"the integration was not finite in {self.stream.sim.nonfinite_steps - before}"
                " steps: they read 0 and the model restarted at equilibrium (no non-finite "
                "sample was published)")
        self._stats["simulated"] += n * self.model_params.dt
        frame = self.node_params.frame_id
        for b in blocks:
            self._pub_accel.publish(messages.table_message(b.stamp_ns, frame, b.rows))
            self._stats["samples"] += len(b.rows)
        self._stats["blocks"] += len(blocks)
        for i in impacts:
            self._pub_impacts.publish(messages.table_message(i.stamp_ns, frame, i.rows))
        self._stats["impacts"] += len(impacts)
        if self._pub_preview:
            pv = self.stream.last_preview
            for pub, tables in zip(self._pub_preview, (pv.accel, pv.peak, pv.impacts)):
                for t in tables:
                    pub.publish(messages.vector3_message(t.stamp_ns, frame, t.rows[0]))
        if self._pub_clock is not None and blocks:
            end_ns = self.stream.stamp_ns(self.stream.virtual_daq.n_out)
            self._pub_clock.publish(Clock(clock=messages.ns_to_time(end_ns)))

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
        try:
            merged = {**self._pending, **updates}
            self.model_params.with_updates(merged)  # validate the whole change
        except BearingSimError as e:
            self.get_logger().warn(f"rejected parameter change: {e}")
            return SetParametersResult(successful=False, reason=str(e))
        self._pending = merged
        return SetParametersResult(successful=True)

    def _after_parameters(self, changes: list[Parameter]) -> None:
        """A change is in (a ``*_cmd`` topic or SetParameters): in real time the stream is
        first brought up to now with the parameters in force, then the change is applied
        there, so it takes effect at the sample of now (plus the DAQ's look-ahead) instead
        of at the next chunk; stream_info says so at once. Paused, it waits for the
        resume."""
        if self._paused or not self._pending:
            return
        if not self._fast and self._clock_started:
            self._tick(apply=False)
        self._apply_pending()

    def _apply_pending(self) -> None:
        if not self._pending:
            return
        updates, self._pending = self._pending, {}
        self.model_params = self.model_params.with_updates(updates)
        self.stream.update(self.model_params)
        self.get_logger().info("applied " + ", ".join(f"{k}={v}" for k, v in updates.items()))
        self._publish_info()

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
            self._start_segment()
            res.message = f"resumed; stamps continue from now (segment {self.stream.segment})"
        else:
            res.message = "already " + ("paused" if self._paused else "running")
        res.success = True
        return res

    def _on_reset(self, req: Trigger.Request, res: Trigger.Response) -> Trigger.Response:
        self._apply_pending()
        self._start_segment(reset=True)
        res.success, res.message = True, f"reset: t = 0, segment {self.stream.segment}"
        return res

    # -- diagnostics ----------------------------------------------------------
    def _publish_diagnostics(self) -> None:
        s = self._stats
        rtf = s["simulated"] / s["busy"] if s["busy"] > 0 else 0.0
        level = DiagnosticStatus.OK
        message = "running" if not self._paused else "paused"
        if s["lag"] > 1.0:
            level, message = DiagnosticStatus.ERROR, f"{s['lag']:.2f} s behind the clock"
        elif s["lag"] > 2 * self.node_params.chunk_period:
            level, message = DiagnosticStatus.WARN, f"{s['lag'] * 1e3:.0f} ms behind the clock"
        nonfinite = self.stream.sim.nonfinite_steps
        now = self.stream.sim.current_params
        if nonfinite and level < DiagnosticStatus.ERROR:
            level = DiagnosticStatus.ERROR
            message = (f"the integration was not finite in {nonfinite} steps (replaced by 0, "
                       "model restarted at equilibrium)")
        values = {"nonfinite_steps": str(nonfinite), "real_time_factor": f"{rtf:.2f}",
                  "lag_s": f"{s['lag']:.6f}",
                  "max_lag_s": f"{s['max_lag']:.6f}", "overruns": str(s["overruns"]),
                  "samples_published": str(s["samples"]), "blocks_published": str(s["blocks"]),
                  "impacts_published": str(s["impacts"]), "daq_rate_hz": f"{float(self.rate):g}",
                  "simulated_s": f"{self.stream.sim.time:.6f}",
                  "speed_rpm": f"{self.model_params.speed_rpm:g}",
                  "radial_load_n": f"{self.model_params.radial_load:g}",
                  # in force now (a ramp's present value, a growing defect's present size)
                  "speed_rpm_in_force": f"{now.speed_rpm:g}",
                  "radial_load_n_in_force": f"{now.radial_load:g}",
                  "defect_length_m_in_force": f"{now.defect.length:g}",
                  "scenario": self.node_params.scenario}
        status = DiagnosticStatus(level=level, name=f"{self.get_name()}: simulator",
                                  message=message, hardware_id="virtual_bearing",
                                  values=[KeyValue(key=k, value=v) for k, v in values.items()])
        arr = DiagnosticArray(status=[status])
        arr.header.stamp = self.get_clock().now().to_msg()
        self._pub_diag.publish(arr)


def _close(node: BearingSimNode) -> int:
    node.get_logger().info(f"stopping: {node._stats['samples']} samples published")
    return 0


def main(args: list[str] | None = None) -> int:
    """Entry point of ``bearing_sim_node``; exits 1 with a message on bad parameters."""
    return run("bearing_sim_node", BearingSimNode, args, close=_close)


if __name__ == "__main__":
    sys.exit(main())
