"""The live server (live/server.py) bound to the simulator nodes, and the views of a stream
(preview, spectra, the monitor's report) that it and the ROS spectra topics draw.

The server's callbacks arrive on the SDK's threads; every call that touches the node (a
parameter, pause, reset) is queued to the node's own thread (:class:`NodeThreadCalls`,
run at every tick of its timer) and answered from there, so that a Foxglove change goes
through the very path of a ROS SetParameters: rclpy's set_parameters, the node's
validation (StreamChannel.propose), the change at the sample of now (bring_in).
"""

from __future__ import annotations

import json
import queue
import threading
from functools import partial
from typing import Any, Callable

from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import PolygonStamped
from rclpy.node import Node
from rclpy.parameter import Parameter

from ..config.settings import monitor_settings_of
from ..live.schemas import encode_view
from ..monitor.live_view import View, ViewWorker
from ..stream import contract

#: preview rate (Hz) of the live waveform when the node's preview_rate is 0 (computed only
#: while a Foxglove client subscribes to a preview channel)
LIVE_PREVIEW_RATE = 1000.0
#: period (s) of the live spectra when the node's spectrum_period is 0
LIVE_PERIOD = 0.5
#: how long a server callback waits for the node's thread (s)
CALL_TIMEOUT = 5.0


class NodeThreadCalls:
    """Functions handed over by other threads, run on the node's thread by
    :meth:`run_pending` (its timer), their results handed back."""

    def __init__(self) -> None:
        self._q: queue.SimpleQueue = queue.SimpleQueue()

    def call(self, fn: Callable[[], Any], timeout: float = CALL_TIMEOUT) -> Any:
        box: dict[str, Any] = {}
        done = threading.Event()
        self._q.put((fn, box, done))
        if not done.wait(timeout):
            raise TimeoutError(f"the node did not answer within {timeout:g} s")
        if "error" in box:
            raise box["error"]
        return box["result"]

    def run_pending(self) -> None:
        while True:
            try:
                fn, box, done = self._q.get_nowait()
            except queue.Empty:
                return
            try:
                box["result"] = fn()
            except Exception as e:  # noqa: BLE001 - handed back to the caller's thread
                box["error"] = e
            done.set()


def native(value: Any) -> Any:
    """A ROS parameter value as a plain Python value (arrays as lists)."""
    if isinstance(value, (list, tuple)) or hasattr(value, "tolist"):
        return list(value)
    return value


class StreamViews:
    """What a StreamChannel shows besides its stream: the ROS spectra topics (when
    ``spectrum_period`` > 0) and a live bearing's channels (when the node serves
    Foxglove). The preview and the spectra are computed only while someone takes them."""

    def __init__(self, channel, live_bearing=None) -> None:
        self.channel, self.live = channel, live_bearing
        np_ = channel.node_params
        self.period = np_.spectrum_period
        self._pubs = ([channel.node.create_publisher(PolygonStamped, channel.topic(spec),
                                                     spec.qos.depth)
                       for spec in contract.SPECTRA] if self.period > 0 else [])
        self.worker: ViewWorker | None = None
        self._info: dict | None = None
        # the live monitor's levels and rules (NodeSettings.monitor_params: None, the defaults)
        self._monitor = (monitor_settings_of("monitor_params", [np_.monitor_params])
                         if np_.monitor_params else None)

    def describe(self, text: str) -> None:
        """A new stream_info (its JSON text): to the view and the live bearing."""
        info = self._info = json.loads(text)
        if self.worker is not None:
            self.worker.describe(info)
        if self.live is not None:
            self.live.publish_info(text, info)

    def after_chunk(self, blocks, impacts) -> None:
        """The chunk's tables were published: the live preview and the views."""
        st = self.channel.stream
        live = self.live
        if live is not None:
            if self.channel.node_params.preview_rate <= 0:  # the live waveform only
                want = LIVE_PREVIEW_RATE if live.wants_preview else 0.0
                if (st.preview is not None) != (want > 0):
                    st.set_preview(want)
            if st.preview is not None:
                live.publish_preview(st.last_preview)
        wanted = bool(self._pubs) or (live is not None and live.wants_view)
        if wanted and self.worker is None and self._info is not None:
            encode = partial(encode_view, frame_id=self.channel.node_params.frame_id,
                             ros=bool(self._pubs))
            self.worker = ViewWorker(self._info, self.period or LIVE_PERIOD, self._on_view,
                                     encode=encode, settings=self._monitor)
        elif not wanted and self.worker is not None:
            self.worker.close(wait=False)  # its last views are for no one
            self.worker = None
        if self.worker is not None:
            self.worker.submit(blocks, impacts)

    def _on_view(self, view: View) -> None:  # the worker's thread
        enc = view.encoded or {}
        for pub, key in zip(self._pubs, ("spectrum_cdr", "envelope_cdr")):
            if key in enc:  # serialized in the view's process (rclpy publishes the bytes)
                pub.publish(enc[key])
        if self.live is not None:
            self.live.publish_view(view)

    def close(self) -> None:
        if self.worker is not None:
            self.worker.close()
            self.worker = None


def status_dict(s: DiagnosticStatus) -> dict:
    level = s.level[0] if isinstance(s.level, (bytes, bytearray)) else int(s.level)
    return {"level": int(level), "name": s.name, "message": s.message,
            "hardware_id": s.hardware_id,
            "values": [{"key": kv.key, "value": kv.value} for kv in s.values]}


class _Host:
    """The parameters of a node as the server names them: ``<node fqn>.<name>``."""

    def __init__(self, calls: NodeThreadCalls) -> None:
        self.calls = calls

    def get_values(self) -> dict[str, Any]:
        return self.calls.call(self._values)

    def set_values(self, updates: dict[str, Any]) -> dict[str, str | None]:
        try:
            return self.calls.call(lambda: self._set(updates))
        except TimeoutError as e:
            return {n: str(e) for n in updates}


class NodeParameters(_Host):
    """A bearing_sim node's parameters, set with rclpy's set_parameters on its thread."""

    def __init__(self, node: Node, names: list[str], calls: NodeThreadCalls) -> None:
        super().__init__(calls)
        self.node, self.names = node, names
        self.prefix = node.get_fully_qualified_name()

    def _values(self) -> dict[str, Any]:
        return {f"{self.prefix}.{n}": native(self.node.get_parameter(n).value)
                for n in self.names}

    def _set(self, updates: dict[str, Any]) -> dict[str, str | None]:
        out: dict[str, str | None] = {}
        for full, value in updates.items():
            name = full[len(self.prefix) + 1:] if full.startswith(self.prefix + ".") else None
            if name not in self.names:
                out[full] = (f"no such parameter (the node's are {self.prefix}.<name>: "
                             f"bearing-sim params)")
                continue
            try:
                result = self.node.set_parameters([Parameter(name, value=value)])[0]
                out[full] = None if result.successful else result.reason
            except Exception as e:  # noqa: BLE001 - rclpy's type and value exceptions
                out[full] = str(e)
        return out


class FleetParameters(_Host):
    """A fleet's model parameters, ``/<bearing>/bearing_sim.<name>``, each change validated
    and brought in as the bearing's command topics are (StreamChannel.propose, bring_in)."""

    def __init__(self, channels, calls: NodeThreadCalls) -> None:
        super().__init__(calls)
        self.channels = {ch.fqn: ch for ch in channels}

    def _values(self) -> dict[str, Any]:
        return {f"{fqn}.{n}": native(v) for fqn, ch in self.channels.items()
                for n, v in ch._pending_params.to_flat().items()}

    def _set(self, updates: dict[str, Any]) -> dict[str, str | None]:
        out: dict[str, str | None] = {}
        for full, value in updates.items():
            fqn, _, name = full.rpartition(".")
            ch = self.channels.get(fqn)
            if ch is None or name not in ch.model_params.to_flat():
                out[full] = "no such parameter (a fleet's are /<bearing>/bearing_sim.<name>)"
                continue
            out[full] = ch.propose({name: value})
            if out[full] is None:
                ch.bring_in()
        return out


def start_server(node: Node, host: _Host | None, services=()):
    """The node's live server (LiveServerError: the SDK missing, the port taken)."""
    from ..live.server import LiveServer

    np_ = node.live_settings
    server = LiveServer(np_.foxglove_host, np_.foxglove_port, node.get_name(), host,
                        list(services))
    node.get_logger().info(f"Foxglove server on {np_.foxglove_host}:{server.port}: open "
                           f"Foxglove, connect to ws://localhost:{server.port} "
                           "(docs/interfaces.md)")
    return server


__all__ = ["CALL_TIMEOUT", "FleetParameters", "LIVE_PERIOD", "LIVE_PREVIEW_RATE",
           "NodeParameters", "NodeThreadCalls", "StreamViews", "native", "start_server",
           "status_dict"]
