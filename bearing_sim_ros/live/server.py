"""The Foxglove live server: the stream, its spectra and the monitor's report on a
WebSocket, the model's parameters and pause/reset to drive it (Foxglove SDK, optional
extra ``live``).

It embeds the SDK's server (protocol ``foxglove.sdk.v1``) in the process that runs the
stream, bound to 127.0.0.1 unless told otherwise. Channels (JSON encoding, schemas in
live/schemas.py) carry the names of the ROS topics they mirror:

- ``<node>/preview/accel``, ``/preview/peak``, ``/preview/impacts``: the preview
  (stream/preview.py); ``<node>/spectrum``, ``<node>/envelope_spectrum``: the spectra
  (monitor/live_view.py); ``<node>/monitor``: the reference monitor's report;
  ``<node>/stream_info``: what ``~/stream_info`` says; ``/diagnostics``: the node's health.

Nothing is encoded for a channel no client subscribes to (``Channel.has_sinks``), and the
host computes the preview and the spectra only while one does. Parameters and services are
handed to a host (ros/live.py), which applies them on the node's own thread through the
ROS parameter path: a change from Foxglove is validated exactly as a ROS SetParameters
(a refusal comes back as the parameter's unchanged value and a status message with the
reason). No rclpy here.
"""

from __future__ import annotations

import json
from typing import Any, Callable, Protocol

from ..errors import LiveServerError
from ..monitor.live_view import View
from ..stream.preview import PreviewTables
from . import schemas

#: what to install for the server (the extra pins the version, requirements.txt)
INSTALL = "pip install 'bearing_sim_ros[live]' (foxglove-sdk)"
#: the protocol the SDK's server speaks (offered by a client in its WebSocket handshake)
SUBPROTOCOL = "foxglove.sdk.v1"


def sdk():
    """The foxglove module, or a clear error saying what to install."""
    try:
        import foxglove.websocket  # noqa: F401

        import foxglove
    except ImportError as e:
        raise LiveServerError(f"foxglove_port: the Foxglove server needs the Foxglove SDK, "
                              f"which is not installed ({e}): {INSTALL}") from None
    return foxglove


class ParameterHost(Protocol):
    """What the server asks of the process that owns the parameters (ros/live.py)."""

    def get_values(self) -> dict[str, Any]:
        """Every parameter by its Foxglove name (``/bearing_sim.speed_rpm``)."""

    def set_values(self, updates: dict[str, Any]) -> dict[str, str | None]:
        """Apply ``updates``; per name None (applied) or the reason it was refused."""


#: a service: (name, request schema name, request JSON schema, handler(request) -> response)
ServiceSpec = tuple[str, str, dict, Callable[[dict], dict]]


class LiveBearing:
    """The channels of one bearing (``prefix``: the node's fully qualified name)."""

    def __init__(self, fg, context, prefix: str, frame_id: str) -> None:
        self.prefix, self.frame_id = prefix.rstrip("/"), frame_id

        def channel(name: str, schema: str):
            return fg.Channel(f"{self.prefix}/{name}", message_encoding="json",
                              schema=fg.Schema(name=schema, encoding="jsonschema",
                                               data=json.dumps(schemas.SCHEMAS[schema]).encode()),
                              context=context)

        v3, poly = "geometry_msgs/msg/Vector3Stamped", "geometry_msgs/msg/PolygonStamped"
        self.preview = [channel(n, v3) for n in ("preview/accel", "preview/peak",
                                                  "preview/impacts")]
        self.spectrum = channel("spectrum", poly)
        self.envelope = channel("envelope_spectrum", poly)
        self.monitor = channel("monitor", "bearing_sim_ros/Monitor")
        self.info = channel("stream_info", "std_msgs/msg/String")
        self._info_msg: str | None = None

    @property
    def wants_preview(self) -> bool:
        return any(c.has_sinks() for c in self.preview)

    @property
    def wants_view(self) -> bool:
        return any(c.has_sinks() for c in (self.spectrum, self.envelope, self.monitor))

    def publish_preview(self, pv: PreviewTables) -> None:
        for ch, tables in zip(self.preview, (pv.accel, pv.peak, pv.impacts)):
            if tables and ch.has_sinks():
                frame = self.frame_id
                for t in tables:
                    x, y, z = t.rows[0].tolist()
                    ch.log(schemas.vector3_json(t.stamp_ns, frame, x, y, z), log_time=t.stamp_ns)

    def publish_view(self, view: View) -> None:
        """A view's messages (those its worker encoded, else encoded here)."""
        enc = view.encoded or schemas.encode_view(view, self.frame_id)
        for ch, key in ((self.spectrum, "spectrum"), (self.envelope, "envelope"),
                        (self.monitor, "monitor")):
            if key in enc and ch.has_sinks():
                ch.log(enc[key], log_time=view.end_ns)

    def publish_info(self, text: str | None = None, info: dict | None = None) -> None:
        """The stream's description, its text and the same parsed (again, without
        ``text``: a new subscriber has it)."""
        if text is not None:
            self._info_msg = json.dumps({"data": text, "info": info})
        if self._info_msg is not None:
            self.info.log(self._info_msg)


class LiveServer:
    """The WebSocket server of a node: :meth:`bearing` adds a bearing's channels."""

    def __init__(self, host: str, port: int, name: str,
                 parameters: ParameterHost | None = None,
                 services: list[ServiceSpec] = ()) -> None:
        fg = self.fg = sdk()
        from foxglove.websocket import Capability

        self.context = fg.Context()
        self.parameters = parameters
        self.bearings: list[LiveBearing] = []
        self._diag = fg.Channel("/diagnostics", message_encoding="json", schema=fg.Schema(
            name="diagnostic_msgs/msg/DiagnosticArray", encoding="jsonschema",
            data=json.dumps(schemas.SCHEMAS["diagnostic_msgs/msg/DiagnosticArray"]).encode()),
            context=self.context)
        caps = [Capability.Parameters] if parameters is not None else []
        fg_services = [self._service(*s) for s in services]
        if fg_services:
            caps.append(Capability.Services)
        try:
            self.server = fg.start_server(
                name=name, host=host, port=port, capabilities=caps,
                server_listener=_listener(self), supported_encodings=["json"],
                services=fg_services or None, context=self.context)
        except Exception as e:  # noqa: BLE001 - the SDK raises its own error for a busy port
            raise LiveServerError(f"foxglove_port {port}: the Foxglove server cannot listen "
                                  f"on {host}:{port}: {e}") from None
        self.port = self.server.port

    @property
    def url(self) -> str:
        return f"ws://localhost:{self.port}"

    def bearing(self, prefix: str, frame_id: str) -> LiveBearing:
        b = LiveBearing(self.fg, self.context, prefix, frame_id)
        self.bearings.append(b)
        return b

    def publish_diagnostics(self, stamp_ns: int, statuses: list[dict]) -> None:
        if self._diag.has_sinks():
            self._diag.log(json.dumps({"header": schemas.header(stamp_ns, ""),
                                       "status": statuses}), log_time=stamp_ns)

    def parameters_changed(self, values: dict[str, Any]) -> None:
        """Tell the clients that follow them (a change from ROS or a command topic)."""
        if values:
            self.server.publish_parameter_values([self.parameter(k, v)
                                                  for k, v in values.items()])

    def parameter(self, name: str, value: Any):
        fg = self.fg
        if isinstance(value, float):
            return fg.Parameter(name, value=value, type=fg.ParameterType.Float64)
        if isinstance(value, (list, tuple)):
            value = list(value)
            if value and all(isinstance(v, float) for v in value):
                return fg.Parameter(name, value=value, type=fg.ParameterType.Float64Array)
        return fg.Parameter(name, value=value)

    def status(self, message: str, error: bool = True) -> None:
        self.server.publish_status(message, self.fg.StatusLevel.Error if error
                                   else self.fg.StatusLevel.Info)

    def _service(self, name: str, type_name: str, request: dict,
                 handler: Callable[[dict], dict]):
        fg = self.fg

        def schema(n: str, s: dict):
            return fg.MessageSchema(encoding="json", schema=fg.Schema(
                name=n, encoding="jsonschema", data=json.dumps(s).encode()))

        def call(req) -> bytes:
            body = json.loads(bytes(req.payload) or b"{}")
            if not isinstance(body, dict):
                raise ValueError(f"{name}: the request must be a JSON object, not {body!r}")
            return json.dumps(handler(body)).encode()

        return fg.Service(name, schema=fg.ServiceSchema(
            name=type_name, request=schema(f"{type_name}_Request", request),
            response=schema(f"{type_name}_Response", schemas.SERVICE_RESPONSE)), handler=call)

    def stop(self) -> None:
        self.server.stop()


def _listener(live: LiveServer):
    """The SDK's callbacks (on its own threads): parameters to the host, stream_info to a
    new subscriber; the SDK's ServerListener gives the others their defaults."""
    from foxglove.websocket import ServerListener

    class Listener(ServerListener):
        def on_subscribe(self, client, channel) -> None:  # noqa: ARG002
            for b in live.bearings:
                if channel.topic == b.info.topic():
                    b.publish_info()

        def on_get_parameters(self, client, param_names, request_id=None):  # noqa: ARG002
            host = live.parameters
            values = host.get_values() if host is not None else {}
            names = param_names or sorted(values)
            return [live.parameter(n, values[n]) for n in names if n in values]

        def on_set_parameters(self, client, parameters, request_id=None):  # noqa: ARG002
            host = live.parameters
            if host is None:
                return []
            updates = {p.name: p.get_value() for p in parameters}
            results = host.set_values(updates)
            for n, reason in results.items():
                if reason is not None:
                    live.status(f"{n} = {updates[n]!r} refused: {reason}")
            values = host.get_values()
            return [live.parameter(n, values[n]) for n in updates if n in values]

    return Listener()
