"""The stream contract: what the bearing_sim node publishes and every reader relies on.

Topic names (relative to the node, so a namespace or a renamed node moves them all), their
message types and QoS, the dtypes of the two tables (samples and impacts) and the schema of
``stream_info``. The node, the offline generator, the monitor and the bag readers take
them from here. Plain data: no ROS, no numba.
"""

from __future__ import annotations

import json
from dataclasses import dataclass

import numpy as np

from ..bag.qos import Qos
from ..errors import StreamError

#: default node name; its fully qualified name is the prefix of every topic below
NODE_NAME = "bearing_sim"
POINTCLOUD2 = "sensor_msgs/msg/PointCloud2"
STRING = "std_msgs/msg/String"
FLOAT64 = "std_msgs/msg/Float64"
DIAGNOSTIC_ARRAY = "diagnostic_msgs/msg/DiagnosticArray"
CLOCK = "rosgraph_msgs/msg/Clock"
VECTOR3_STAMPED = "geometry_msgs/msg/Vector3Stamped"
POLYGON_STAMPED = "geometry_msgs/msg/PolygonStamped"


@dataclass(frozen=True)
class TopicSpec:
    """A topic of the node: name relative to the node (``accel`` is ``~/accel``), or
    absolute (``/diagnostics``), its type and the QoS it is offered with."""

    name: str
    type: str
    qos: Qos

    @property
    def relative(self) -> str:
        """The name as the node creates it (``~/accel`` or ``/diagnostics``)."""
        return self.name if self.name.startswith("/") else f"~/{self.name}"

    def absolute(self, node_fqn: str = "/" + NODE_NAME) -> str:
        """The full name for a node ``node_fqn`` (``/ns/bearing_sim``)."""
        return self.name if self.name.startswith("/") else f"{node_fqn.rstrip('/')}/{self.name}"


#: impacts keep a deep history so that a late subscriber of a recording misses none
IMPACT_DEPTH = 1000
ACCEL = TopicSpec("accel", POINTCLOUD2, Qos(depth=10))  # depth: history_depth() at run time
IMPACTS = TopicSpec("impacts", POINTCLOUD2, Qos(depth=IMPACT_DEPTH))
STREAM_INFO = TopicSpec("stream_info", STRING, Qos(depth=1, durability="transient_local"))
SPEED_CMD = TopicSpec("speed_rpm_cmd", FLOAT64, Qos(depth=10))
LOAD_CMD = TopicSpec("radial_load_cmd", FLOAT64, Qos(depth=10))
DIAGNOSTICS = TopicSpec("/diagnostics", DIAGNOSTIC_ARRAY, Qos(depth=10))
CLOCK_TOPIC = TopicSpec("/clock", CLOCK, Qos(depth=10))
#: the plottable preview (stream/preview.py), published when preview_rate > 0
PREVIEW_ACCEL = TopicSpec("preview/accel", VECTOR3_STAMPED, Qos(depth=1000))
PREVIEW_PEAK = TopicSpec("preview/peak", VECTOR3_STAMPED, Qos(depth=1000))
PREVIEW_IMPACTS = TopicSpec("preview/impacts", VECTOR3_STAMPED, Qos(depth=1000))
PREVIEW = (PREVIEW_ACCEL, PREVIEW_PEAK, PREVIEW_IMPACTS)
#: the analyser's screen (monitor/live_view.py), published when spectrum_period > 0: the
#: spectrum and the envelope spectrum of the monitor's window, the fault frequencies marked
SPECTRUM = TopicSpec("spectrum", POLYGON_STAMPED, Qos(depth=10))
ENVELOPE_SPECTRUM = TopicSpec("envelope_spectrum", POLYGON_STAMPED, Qos(depth=10))
SPECTRA = (SPECTRUM, ENVELOPE_SPECTRUM)
#: services of the node (relative names): std_srvs/SetBool pause, std_srvs/Trigger reset
PAUSE_SERVICE, RESET_SERVICE = "~/pause", "~/reset"
#: what a recording of the stream holds (offline bags: these three)
RECORDED = (ACCEL, IMPACTS, STREAM_INFO)

#: channels of an acceleration block: (field, numpy dtype, unit)
BLOCK_FIELDS = (("housing_accel", "<f4", "m/s^2"), ("shaft_accel", "<f4", "m/s^2"),
                ("n_lz", "u1", "1"), ("clipped", "u1", "1"))
#: fields of an impact row
IMPACT_FIELDS = (("ball", "u1", "1"), ("force", "<f8", "N"), ("x_cmax", "<f8", "m"),
                 ("velocity", "<f8", "m/s"), ("duration", "<f8", "s"))
BLOCK_DTYPE = np.dtype([(n, c) for n, c, _ in BLOCK_FIELDS])
IMPACT_DTYPE = np.dtype([(n, c) for n, c, _ in IMPACT_FIELDS])

STAMP_RULE = "stamp of sample k of a segment = segment_origin_ns + round(k / rate * 1e9)"
#: keys every stream_info holds (docs/interfaces.md); readers may rely on them
INFO_KEYS = ("sample_rate_hz", "sample_rate_exact", "segment", "segment_origin_ns",
             "segment_first_sample", "gaps", "last_gap", "stamp_rule", "max_block_samples",
             "frame_id", "channels", "impact_fields", "parameters", "parameters_since_ns",
             "daq", "scenario", "time_mode")


def info_text(fields: dict) -> str:
    """The JSON text of a stream_info from its fields (every key of INFO_KEYS)."""
    missing = [k for k in INFO_KEYS if k not in fields]
    if missing:
        raise StreamError(f"stream_info lacks {', '.join(missing)}")
    return json.dumps(fields, sort_keys=True)


def parse_info(text: str) -> dict:
    """A stream_info's fields, checked against the schema (StreamError if it is not one)."""
    try:
        info = json.loads(text)
    except ValueError as e:
        raise StreamError(f"stream_info is not JSON: {e}") from None
    if not isinstance(info, dict):
        raise StreamError("stream_info is not a JSON object")
    missing = [k for k in ("sample_rate_hz", "parameters") if k not in info]
    if missing:
        raise StreamError(f"stream_info lacks {', '.join(missing)}")
    return info
