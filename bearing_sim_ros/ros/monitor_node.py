"""The ``bearing_monitor`` node: a reference condition-monitoring consumer.

    bearing_monitor --ros-args [-p window:=1.0] [-p publish_period:=0.5]

Subscribes to /bearing_sim/accel (and the N_LZ channel in it), /bearing_sim/impacts and
the latched /bearing_sim/stream_info (rate and parameters, hence BPFO), runs
:class:`~bearing_sim_ros.monitor.analysis.BlockAnalyzer` block by block and publishes
/diagnostics (OK/WARN/ERROR from thresholds) and ~/indicators
(std_msgs/Float64MultiArray, one labelled entry per indicator, for plotting).
"""

from __future__ import annotations

import json
import sys
from typing import Any

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import PointCloud2
from std_msgs.msg import Float64MultiArray, MultiArrayDimension, String

from ..monitor.analysis import INDICATORS, BlockAnalyzer, Thresholds
from ..monitor.offline import analyzer_for
from ..physics.model import derive
from ..physics.parameters import from_flat
from .messages import decode_table, time_to_ns
from .runner import run


class MonitorNode(Node):
    def __init__(self, **kwargs: Any) -> None:
        super().__init__("bearing_monitor", **kwargs)
        th = Thresholds()  # the analysis defaults, one source
        self.cfg = {n: self.declare_parameter(n, d).value for n, d in (
            ("source", "/bearing_sim"), ("window", 1.0), ("publish_period", 0.5),
            ("band_low", 0.0), ("band_high", 0.0), ("spectral_kurtosis", True),
            ("kurtosis_warn", th.kurtosis[0]), ("kurtosis_error", th.kurtosis[1]),
            ("crest_warn", th.crest_factor[0]), ("crest_error", th.crest_factor[1]),
            ("envelope_warn", th.env_bpfo_1x[0]), ("envelope_error", th.env_bpfo_1x[1]))}
        c = self.cfg
        self.thresholds = Thresholds((c["kurtosis_warn"], c["kurtosis_error"]),
                                     (c["crest_warn"], c["crest_error"]),
                                     (c["envelope_warn"], c["envelope_error"]))
        self.analyzer: BlockAnalyzer | None = None
        self._key = None
        src = c["source"].rstrip("/")
        reliable = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
        self.create_subscription(PointCloud2, f"{src}/accel", self._on_block, reliable)
        self.create_subscription(PointCloud2, f"{src}/impacts", self._on_impact, reliable)
        self.create_subscription(String, f"{src}/stream_info", self._on_info, QoSProfile(
            depth=1, reliability=ReliabilityPolicy.RELIABLE,
            durability=DurabilityPolicy.TRANSIENT_LOCAL))
        self._pub_diag = self.create_publisher(DiagnosticArray, "/diagnostics", 10)
        self._pub_ind = self.create_publisher(Float64MultiArray, "~/indicators", 10)
        self.create_timer(float(c["publish_period"]), self._publish)

    def _on_info(self, msg: String) -> None:
        info = json.loads(msg.data)
        bpfo = derive(from_flat(info["parameters"])).kin.bpfo
        key = (info["sample_rate_hz"], json.dumps(info["parameters"], sort_keys=True),
               info["segment"])
        if key == self._key:
            return
        self._key = key
        band = ((self.cfg["band_low"], self.cfg["band_high"])
                if self.cfg["band_high"] > self.cfg["band_low"] > 0 else None)
        self.analyzer = analyzer_for(info, window=self.cfg["window"], band=band,
                                     spectral_kurtosis=self.cfg["spectral_kurtosis"],
                                     thresholds=self.thresholds)
        self.get_logger().info(f"analysing {info['sample_rate_hz']:g} Hz, BPFO {bpfo:.2f} Hz")

    def _on_block(self, msg: PointCloud2) -> None:
        if self.analyzer is not None:
            rows = decode_table(msg)
            self.analyzer.add_block(time_to_ns(msg.header.stamp), rows["housing_accel"],
                                    rows["n_lz"])

    def _on_impact(self, msg: PointCloud2) -> None:
        if self.analyzer is not None:
            self.analyzer.add_impact(time_to_ns(msg.header.stamp))

    def _publish(self) -> None:
        if self.analyzer is None:
            return
        r = self.analyzer.report()
        status = DiagnosticStatus(
            level=bytes([r.level]), name="bearing_monitor: condition",
            message="; ".join(r.reasons) or "no indicator above its threshold",
            hardware_id="virtual_bearing",
            values=[KeyValue(key=k, value=f"{r.values[k]:.6g}") for k in INDICATORS])
        arr = DiagnosticArray(status=[status])
        arr.header.stamp = self.get_clock().now().to_msg()
        self._pub_diag.publish(arr)
        ind = Float64MultiArray(data=[float(r.values[k]) for k in INDICATORS])
        ind.layout.dim = [MultiArrayDimension(label=k, size=1, stride=1) for k in INDICATORS]
        self._pub_ind.publish(ind)


def main(args: list[str] | None = None) -> int:
    """Entry point of ``bearing_monitor``."""
    return run("bearing_monitor", MonitorNode, args)


if __name__ == "__main__":
    sys.exit(main())
