"""The node's Foxglove server (issue 28) seen by a real client of the protocol: the Node.js
``@foxglove/ws-protocol`` client (tests/live/client), speaking ``foxglove.sdk.v1``. The
node runs in this process (its published blocks are the stream's own samples the test
compares with), spun by an executor in a thread; the server binds to 127.0.0.1."""

from __future__ import annotations

import json
import socket
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("foxglove")
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "live"))
from probe import Probe, available, free_port  # noqa: E402

from bearing_sim_ros.monitor.configure import analyzer_for  # noqa: E402
from bearing_sim_ros.monitor.diagnosis import fault_range_top  # noqa: E402
from bearing_sim_ros.monitor.live_view import SPECTRUM_TOP, spectrum_rows  # noqa: E402

pytestmark = pytest.mark.skipif(available() is not None, reason=str(available()))
NODE = "/bearing_sim"
TOPICS = {f"{NODE}/preview/accel": "geometry_msgs/msg/Vector3Stamped",
          f"{NODE}/preview/peak": "geometry_msgs/msg/Vector3Stamped",
          f"{NODE}/preview/impacts": "geometry_msgs/msg/Vector3Stamped",
          f"{NODE}/spectrum": "geometry_msgs/msg/PolygonStamped",
          f"{NODE}/envelope_spectrum": "geometry_msgs/msg/PolygonStamped",
          f"{NODE}/monitor": "bearing_sim_ros/Monitor",
          f"{NODE}/stream_info": "std_msgs/msg/String",
          "/diagnostics": "diagnostic_msgs/msg/DiagnosticArray"}


@pytest.fixture
def live_node():
    """make(**parameters) -> (node, port, blocks, infos): the node spinning in a thread;
    ``blocks`` collects (stamp_ns, rows) of every ~/accel message, ``infos`` every
    stream_info."""
    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.parameter import Parameter

    from bearing_sim_ros.ros.messages import decode_table, time_to_ns
    from bearing_sim_ros.ros.node import BearingSimNode

    rclpy.init()
    made, stop = [], threading.Event()

    def make(**settings):
        port = free_port()
        overrides = [Parameter(k, value=v) for k, v in
                     {"foxglove_port": port, **settings}.items()]
        node = BearingSimNode(parameter_overrides=overrides)
        blocks, infos = [], []
        pub = node.channel._pub_accel.publish
        node.channel._pub_accel.publish = lambda m: (
            blocks.append((time_to_ns(m.header.stamp), decode_table(m).copy())), pub(m))
        info = node.channel._pub_info.publish
        node.channel._pub_info.publish = lambda m: (infos.append(json.loads(m.data)), info(m))
        node.channel.publish_info()  # the one of the start, again: into ``infos``
        executor = SingleThreadedExecutor()
        executor.add_node(node)

        def spin():
            while not stop.is_set():
                executor.spin_once(timeout_sec=0.05)

        t = threading.Thread(target=spin, daemon=True)
        t.start()
        made.append((node, executor, t))
        return node, port, blocks, infos

    try:
        yield make
    finally:
        stop.set()
        for node, executor, t in made:
            t.join(timeout=10)
            node.close()
            executor.remove_node(node)
            node.destroy_node()
        rclpy.shutdown()


@pytest.fixture
def probes():
    made = []

    def make(port, services=True):
        p = Probe(f"ws://127.0.0.1:{port}")
        made.append(p)
        p.wait(lambda: p.of("advertise") and (p.of("advertiseServices") or not services),
               what_for="channels")
        return p

    yield make
    for p in made:
        p.close()


def sample_at(blocks, rate, stamp_ns):
    """The row of the block sample stamped ``stamp_ns`` (a preview row's instant)."""
    for t0, rows in blocks:
        k = round((stamp_ns - t0) * 1e-9 * rate)
        if 0 <= k < len(rows) and abs(t0 + round(k * 1e9 / rate) - stamp_ns) <= 1:
            return rows[k]
    return None


def window(blocks, rate, start_ns, n):
    """n published housing samples from the one stamped ``start_ns`` on."""
    out = []
    for t0, rows in blocks:
        end = t0 + round(len(rows) * 1e9 / rate)
        if end <= start_ns:
            continue
        k = max(0, round((start_ns - t0) * 1e-9 * rate))
        out.append(rows[k:])
        if sum(len(r) for r in out) >= n:
            break
    cat = np.concatenate(out)[:n]
    return cat["housing_accel"], cat["n_lz"]


def stamp(msg):
    s = msg["data"]["header"]["stamp"]
    return s["sec"] * 1_000_000_000 + s["nanosec"]


def test_channels_waveform_and_spectra_are_the_streams(live_node, probes):
    """Connects with foxglove.sdk.v1, lists every channel with its schema, and what it
    receives is the stream's own: each preview row is the published sample at its stamp
    (bit for bit), each spectrum and the monitor's report are those of the published
    samples of their window (recomputed here: 1e-5 relative)."""
    rate = 12000.0
    node, port, blocks, infos = live_node(daq_rate=rate)
    p = probes(port)
    assert p.of("open")[0]["protocol"] == "foxglove.sdk.v1"
    info = p.of("serverInfo")[0]["info"]
    assert {"parameters", "services"} <= set(info["capabilities"])
    chans = p.channels()
    for topic, schema in TOPICS.items():
        assert chans[topic]["schemaName"] == schema, topic
        assert chans[topic]["encoding"] == "json"
        assert json.loads(chans[topic]["schema"])["type"] == "object"
    services = {s["name"]: s for e in p.of("advertiseServices") for s in e["services"]}
    assert services[f"{NODE}/pause"]["type"] == "std_srvs/srv/SetBool"
    assert services[f"{NODE}/reset"]["type"] == "std_srvs/srv/Trigger"

    p.send(cmd="subscribe", topics=list(TOPICS))
    p.wait(lambda: len(p.messages(f"{NODE}/spectrum")) >= 2, 30, "two spectra")
    p.wait(lambda: p.messages("/diagnostics"), 5, "diagnostics")

    si = p.messages(f"{NODE}/stream_info")[-1]["data"]
    assert si["info"] == json.loads(si["data"]) == infos[-1]
    acc = p.messages(f"{NODE}/preview/accel")
    assert len(acc) > 500  # 1000 per second
    for m in acc[::50]:
        row = sample_at(blocks, rate, stamp(m))
        assert row is not None
        v = m["data"]["vector"]
        assert (v["x"], v["y"], v["z"]) == (float(row["housing_accel"]),
                                            float(row["shaft_accel"]), float(row["n_lz"]))

    an = analyzer_for(infos[-1], exact_window=True)
    spec = p.messages(f"{NODE}/spectrum")[-1]
    t0 = stamp(spec)
    env = next(m for m in p.messages(f"{NODE}/envelope_spectrum") if stamp(m) == t0)
    mon = next(m for m in p.messages(f"{NODE}/monitor")
               if m["data"]["window_start_ns"] == t0)
    h, n = window(blocks, rate, t0, an.window)
    an.add_block(t0, h, n)
    r = an.report()
    fr = an.frequencies
    for msg, f, a, top in ((spec, r.spectra.f, r.spectra.a, SPECTRUM_TOP * rate),
                           (env, r.spectra.fe, r.spectra.ae, fault_range_top(fr))):
        ref = spectrum_rows(f, a, top, fr)
        pts = msg["data"]["polygon"]["points"]
        got = np.array([(q["x"], q["y"], q["z"]) for q in pts])
        assert got.shape == (len(ref), 3)
        np.testing.assert_allclose(got[:, 0], ref["x"], rtol=1e-6)
        np.testing.assert_allclose(got[:, 1], ref["y"], rtol=1e-5, atol=1e-9)
        np.testing.assert_array_equal(got[:, 2], ref["z"])
        assert set(got[:, 2]) >= {0.0, 1.0, 2.0, 3.0, 4.0, 5.0}  # curve and every mark
    md = mon["data"]
    assert md["fault"] == r.diagnosis.fault
    assert md["indicators"]["kurtosis"] == pytest.approx(r.values["kurtosis"], rel=1e-9)
    assert md["level"] == r.level
    assert md["evidence"]["outer race"][0]["name"] == "BPFO"
    diag = p.messages("/diagnostics")[-1]["data"]["status"][0]
    assert diag["name"] == "bearing_sim: simulator"
    assert {kv["key"] for kv in diag["values"]} >= {"real_time_factor", "lag_s", "gaps"}


def test_parameters_and_services_take_the_ros_path(live_node, probes):
    """A parameter set from Foxglove reaches the stream (stream_info says it); a bad one is
    refused with the ROS path's own reason and the stream runs on; read-only ones are
    refused; pause stops the stream and resume continues it, as the ROS services do."""
    node, port, blocks, infos = live_node(daq_rate=12000.0)
    p = probes(port)
    p.send(cmd="getParameters", names=[], id="all")
    got = p.wait(lambda: p.of("parameterValues", id="all"), what_for="parameters")[0]
    values = {q["name"]: q["value"] for q in got["parameters"]}
    assert values[f"{NODE}.speed_rpm"] == node.model_params.speed_rpm
    assert values[f"{NODE}.daq_rate"] == 12000.0
    assert len(values) > 40  # model, DAQ and node parameters

    p.send(cmd="setParameters", id="ok",
           parameters=[{"name": f"{NODE}.speed_rpm", "value": 1234.5}])
    ok = p.wait(lambda: p.of("parameterValues", id="ok"), what_for="the change")[0]
    assert ok["parameters"] == [{"name": f"{NODE}.speed_rpm", "value": 1234.5,
                                 "type": "float64"}]
    p.wait(lambda: infos[-1]["parameters"]["speed_rpm"] == 1234.5, 5, "stream_info")
    assert node.stream.sim.current_params.speed_rpm == 1234.5

    for name, value, says in (("speed_rpm", -5.0, "speed_rpm"),
                              ("daq_rate", 51200.0, "read-only"),
                              ("radial_load", "heavy", "type")):
        before = len(blocks)
        p.send(cmd="setParameters", id=name,
               parameters=[{"name": f"{NODE}.{name}", "value": value}])
        back = p.wait(lambda n=name: p.of("parameterValues", id=n), what_for=name)[0]
        assert back["parameters"][0]["value"] == values[f"{NODE}.{name}"] if name != \
            "speed_rpm" else back["parameters"][0]["value"] == 1234.5
        status = p.wait(lambda n=name: [s for s in p.of("status")
                                        if f"{NODE}.{n} = " in s["status"]["message"]],
                        what_for=f"the refusal of {name}")[0]["status"]
        assert status["level"] == 2 and says in status["message"].lower() or \
            says in status["message"], status
        p.wait(lambda b=before: len(blocks) > b + 10, 5, "the stream after a refusal")
    assert infos[-1]["parameters"]["speed_rpm"] == 1234.5

    p.send(cmd="call", service=f"{NODE}/pause", request={"data": True}, callId=1)
    res = p.wait(lambda: p.of("serviceCallResponse", callId=1), what_for="pause")[0]
    assert res["data"]["success"] and "paused" in res["data"]["message"]
    time.sleep(0.3)
    n_paused = len(blocks)
    time.sleep(0.5)
    assert len(blocks) == n_paused
    p.send(cmd="call", service=f"{NODE}/pause", request={"data": False}, callId=2)
    res = p.wait(lambda: p.of("serviceCallResponse", callId=2), what_for="resume")[0]
    assert "resumed" in res["data"]["message"]
    p.wait(lambda: len(blocks) > n_paused + 10, 5, "blocks after the resume")
    p.send(cmd="call", service=f"{NODE}/reset", request={}, callId=3)
    res = p.wait(lambda: p.of("serviceCallResponse", callId=3), what_for="reset")[0]
    assert res["data"]["success"] and "reset" in res["data"]["message"]


def test_clients_that_stall_leave_or_join_change_nothing_in_the_stream(live_node, probes):
    """A slow client (its socket no longer read), a second client and a client killed
    mid-stream: the stream's blocks stay continuous (no gap, one segment) and the node
    keeps its pace (publishing goes on throughout)."""
    rate = 51200.0
    node, port, blocks, infos = live_node(daq_rate=rate)
    all_topics = list(TOPICS)
    slow, other = probes(port), probes(port)
    for p in (slow, other):
        p.send(cmd="subscribe", topics=all_topics)
    other.wait(lambda: len(other.messages(f"{NODE}/spectrum")) >= 1, 30, "a spectrum")
    slow.send(cmd="stall")
    third = probes(port)
    third.send(cmd="subscribe", topics=all_topics)
    third.wait(lambda: len(third.messages(f"{NODE}/preview/accel")) > 100, 10, "previews")
    third.kill()  # gone without a goodbye
    n0, t0 = len(blocks), time.monotonic()
    time.sleep(3.0)
    other.wait(lambda: len(other.messages(f"{NODE}/spectrum")) >= 4, 20, "more spectra")
    published = (len(blocks) - n0) * (rate * node.node_params.chunk_period)
    assert published >= 0.5 * rate * (time.monotonic() - t0)  # no stall
    stamps = [(t, t + round(len(r) * 1e9 / rate)) for t, r in blocks]
    jumps = [b[0] - a[1] for a, b in zip(stamps, stamps[1:])]
    assert max(map(abs, jumps)) <= 1, jumps  # no gap (the stamp rule's rounding: 1 ns)
    assert {i["segment"] for i in infos} == {1} and node.stream.gaps == 0
    assert node.channel.views.worker.dropped == 0


def test_without_the_sdk_the_node_says_what_to_install(monkeypatch):
    from bearing_sim_ros.errors import LiveServerError
    from bearing_sim_ros.live import server

    monkeypatch.setitem(sys.modules, "foxglove", None)
    with pytest.raises(LiveServerError, match=r"pip install 'bearing_sim_ros\[live\]'"):
        server.sdk()


def test_a_taken_port_is_a_clear_error():
    from bearing_sim_ros.errors import EXIT_BAD_INPUT, LiveServerError
    from bearing_sim_ros.live.server import LiveServer

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        s.listen()
        port = s.getsockname()[1]
        with pytest.raises(LiveServerError, match=f"foxglove_port {port}") as e:
            LiveServer("127.0.0.1", port, "test")
        assert e.value.exit_status == EXIT_BAD_INPUT


def test_the_fleet_serves_every_bearing_and_its_parameters(tmp_path, probes):
    """The fleet node's server: each bearing's channels under its name, its model
    parameters as /<name>/bearing_sim.<parameter>, a change validated as its command
    topics are (a refusal with the reason)."""
    import subprocess

    root = Path(__file__).resolve().parents[2]
    fleet = tmp_path / "fleet.yaml"
    fleet.write_text(f"bearings:\n  a:\n    params: [{root}/config/default.yaml]\n"
                     f"    set: {{daq_rate: 12800.0}}\n  b:\n"
                     f"    params: [{root}/config/inner_race_100N.yaml]\n")
    port = free_port()
    proc = subprocess.Popen([sys.executable, "-m", "bearing_sim_ros.ros.fleet_node",
                             "--ros-args", "-p", f"fleet_file:={fleet}", "-p",
                             f"foxglove_port:={port}"], cwd=root, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 60
        while True:  # the server listens once the fleet is built
            try:
                socket.create_connection(("127.0.0.1", port), timeout=1).close()
                break
            except OSError:
                assert proc.poll() is None and time.monotonic() < deadline, \
                    proc.stderr.read() if proc.poll() is not None else "no server"
                time.sleep(0.2)
        p = probes(port, services=False)
        p.wait(lambda: len(p.channels()) >= 15, 10, "every channel")  # 2 x 7 and /diagnostics
        chans = p.channels()
        for b in ("a", "b"):
            for t in ("preview/accel", "spectrum", "envelope_spectrum", "monitor",
                      "stream_info"):
                assert f"/{b}/bearing_sim/{t}" in chans
        p.send(cmd="subscribe", topics=["/b/bearing_sim/stream_info",
                                        "/a/bearing_sim/preview/accel"])
        p.wait(lambda: p.messages("/b/bearing_sim/stream_info"), 10, "b's stream_info")
        p.wait(lambda: p.messages("/a/bearing_sim/preview/accel"), 10, "a's preview")
        p.send(cmd="setParameters", id="b",
               parameters=[{"name": "/b/bearing_sim.speed_rpm", "value": 1700.0}])
        got = p.wait(lambda: p.of("parameterValues", id="b"), what_for="b's change")[0]
        assert got["parameters"][0]["value"] == 1700.0
        p.wait(lambda: p.messages("/b/bearing_sim/stream_info")[-1]["data"]["info"]
               ["parameters"]["speed_rpm"] == 1700.0, 10, "b's new stream_info")
        p.send(cmd="setParameters", id="bad",
               parameters=[{"name": "/a/bearing_sim.radial_load", "value": -1.0}])
        p.wait(lambda: p.of("parameterValues", id="bad"), what_for="the refusal")
        status = p.wait(lambda: [s for s in p.of("status") if "radial_load" in
                                 s["status"]["message"]], what_for="its reason")[0]
        assert "radial_load" in status["status"]["message"] and status["status"]["level"] == 2
    finally:
        proc.terminate()
        proc.wait(timeout=30)
