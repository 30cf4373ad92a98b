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

from ..config.settings import MonitorSettings
from ..errors import BearingSimError
from ..monitor.analysis import INDICATORS, BlockAnalyzer
from ..monitor.configure import analyzer_for
from ..stream import contract
from . import params
from .messages import decode_table, time_to_ns
from .runner import run


class MonitorNode(Node):
    def __init__(self, **kwargs: Any) -> None:
        super().__init__("bearing_monitor", **kwargs)
        self.cfg = params.declare_settings(self, MonitorSettings)
        self.analyzer: BlockAnalyzer | None = None
        self._key = None
        src = self.cfg.source
        reliable = QoSProfile(depth=contract.IMPACT_DEPTH, reliability=ReliabilityPolicy.RELIABLE)
        self.create_subscription(PointCloud2, contract.ACCEL.absolute(src), self._on_block,
                                 reliable)
        self.create_subscription(PointCloud2, contract.IMPACTS.absolute(src), self._on_impact,
                                 reliable)
        self.create_subscription(String, contract.STREAM_INFO.absolute(src), self._on_info,
                                 QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                                            durability=DurabilityPolicy.TRANSIENT_LOCAL))
        self._pub_diag = self.create_publisher(DiagnosticArray, contract.DIAGNOSTICS.relative,
                                               contract.DIAGNOSTICS.qos.depth)
        self._pub_ind = self.create_publisher(Float64MultiArray, "~/indicators", 10)
        self.create_timer(self.cfg.publish_period, self._publish)

    def _on_info(self, msg: String) -> None:
        try:
            info = contract.parse_info(msg.data)
        except BearingSimError as e:
            self.get_logger().error(f"ignoring a stream_info that cannot be read: {e}")
            return
        key = (info["sample_rate_hz"], json.dumps(info["parameters"], sort_keys=True),
               info["segment"])
        if key == self._key:
            return
        self._key = key
        self.analyzer = analyzer_for(info, self.cfg, window=self.cfg.window,
                                     band=self.cfg.band,
                                     spectral_kurtosis=self.cfg.spectral_kurtosis)
        self.get_logger().info(f"analysing {info['sample_rate_hz']:g} Hz, BPFO "
                               f"{self.analyzer.bpfo:.2f} Hz")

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
            values=[KeyValue(key=k, value=f"{r.values[k]:.6g}") for k in INDICATORS]
            + ([KeyValue(key="fault", value=r.diagnosis.summary())] if r.diagnosis else []))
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
