"""JSON schemas of the live channels (Foxglove's JSON encoding), and the messages in them.

Each message mirrors the ROS message of the topic of the same name field by field
(``header.stamp.sec`` ...), so that a Foxglove layout reads a live connection and a bag the
same way (foxglove/bearing_sim_layout.json). Plain data: no foxglove, no rclpy.
"""

from __future__ import annotations

import json

import numpy as np

from ..monitor.live_view import View, report_json
from ..offline.record import encode_polygon

_TIME = {"type": "object", "properties": {"sec": {"type": "integer"},
                                          "nanosec": {"type": "integer"}}}
_HEADER = {"type": "object", "properties": {"stamp": _TIME, "frame_id": {"type": "string"}}}
_XYZ = {"type": "object", "properties": {k: {"type": "number"} for k in "xyz"}}

#: schema name -> JSON schema
SCHEMAS = {
    "geometry_msgs/msg/Vector3Stamped": {
        "type": "object", "title": "geometry_msgs/msg/Vector3Stamped",
        "description": "A preview row (docs/interfaces.md: stream/preview.py)",
        "properties": {"header": _HEADER, "vector": _XYZ}},
    "geometry_msgs/msg/PolygonStamped": {
        "type": "object", "title": "geometry_msgs/msg/PolygonStamped",
        "description": "A spectrum: points x = frequency (Hz), y = amplitude (m/s^2), z = 0 "
                       "for the curve, else the code of a fault-frequency mark "
                       "(1 1X, 2 FTF, 3 BPFO, 4 BPFI, 5 2xBSF; monitor/live_view.py)",
        "properties": {"header": _HEADER, "polygon": {
            "type": "object", "properties": {"points": {"type": "array", "items": _XYZ}}}}},
    "std_msgs/msg/String": {
        "type": "object", "title": "std_msgs/msg/String",
        "description": "stream_info: data is its JSON text, info the same parsed",
        "properties": {"data": {"type": "string"}, "info": {"type": "object"}}},
    "diagnostic_msgs/msg/DiagnosticArray": {
        "type": "object", "title": "diagnostic_msgs/msg/DiagnosticArray",
        "properties": {"header": _HEADER, "status": {"type": "array", "items": {
            "type": "object", "properties": {
                "level": {"type": "integer"}, "name": {"type": "string"},
                "message": {"type": "string"}, "hardware_id": {"type": "string"},
                "values": {"type": "array", "items": {"type": "object", "properties": {
                    "key": {"type": "string"}, "value": {"type": "string"}}}}}}}}},
    "bearing_sim_ros/Monitor": {
        "type": "object", "title": "bearing_sim_ros/Monitor",
        "description": "The reference monitor's report over its window (the bearing_monitor "
                       "node's, computed in the node): level, fault type and evidence, "
                       "indicators (docs/monitor.md)",
        "properties": {"header": _HEADER, "level": {"type": "integer"},
                       "level_name": {"type": "string"}, "message": {"type": "string"},
                       "fault": {"type": ["string", "null"]},
                       "fault_code": {"type": ["integer", "null"]},
                       "fault_summary": {"type": ["string", "null"]},
                       "fault_strong": {"type": ["boolean", "null"]},
                       "fault_score": {"type": ["number", "null"]},
                       "indicators": {"type": "object"}, "evidence": {"type": "object"},
                       "window_start_ns": {"type": ["integer", "null"]},
                       "window_samples": {"type": "integer"}, "end_ns": {"type": "integer"}}},
}
#: service request/response schemas (JSON encoding), named as the ROS services' types
SET_BOOL_REQUEST = {"type": "object", "properties": {"data": {"type": "boolean"}}}
TRIGGER_REQUEST = {"type": "object", "properties": {}}
SERVICE_RESPONSE = {"type": "object", "properties": {"success": {"type": "boolean"},
                                                     "message": {"type": "string"}}}


def header(stamp_ns: int, frame_id: str) -> dict:
    sec, nsec = divmod(int(stamp_ns), 1_000_000_000)
    return {"stamp": {"sec": sec, "nanosec": nsec}, "frame_id": frame_id}


def vector3_json(stamp_ns: int, frame_id: str, x: float, y: float, z: float) -> str:
    """A preview row as geometry_msgs/Vector3Stamped JSON text, written directly (2000 a
    second at 2 MHz: json.dumps of a dict took a sixth of the node's time); finite values
    only (the preview's)."""
    sec, nsec = divmod(int(stamp_ns), 1_000_000_000)
    return (f'{{"header": {{"stamp": {{"sec": {sec}, "nanosec": {nsec}}}, "frame_id": '
            f'{json.dumps(frame_id)}}}, "vector": {{"x": {x!r}, "y": {y!r}, "z": {z!r}}}}}')


def polygon(stamp_ns: int, frame_id: str, rows: np.ndarray) -> dict:
    """A spectrum table; the float32 values as the bag's Point32s hold them."""
    pts = [{"x": x, "y": y, "z": z} for x, y, z in rows.tolist()]
    return {"header": header(stamp_ns, frame_id), "polygon": {"points": pts}}


def encode_view(view: View, frame_id: str, ros: bool = False) -> dict:
    """The live messages of a view as JSON bytes (``spectrum``, ``envelope``, ``monitor``)
    and with ``ros`` the spectra topics' CDR (``spectrum_cdr``, ``envelope_cdr``): made
    where the view is drawn (monitor/live_view.py, ViewWorker), sent as they are."""
    out = {}
    for key, t in (("spectrum", view.spectrum), ("envelope", view.envelope)):
        if t is None:
            continue
        out[key] = json.dumps(polygon(t.stamp_ns, frame_id, t.rows)).encode()
        if ros:  # the bytes `bearing-sim record` writes
            out[f"{key}_cdr"] = encode_polygon(t, frame_id)
    out["monitor"] = json.dumps({"header": header(view.end_ns, frame_id), **report_json(view)},
                                allow_nan=False).encode()
    return out
