"""The bearing_sim node in its own process, against subscribers in other processes."""

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from bearing_sim_ros.physics.kinematics import kinematics

sys.path.insert(0, str(Path(__file__).resolve().parent))
from services import call as call_service  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
LISTENER = Path(__file__).with_name("listener.py")
PERIOD = kinematics(1500.0, 32.94e-3, 8.7e-3, 7).ball_pass_period
FIRST_IMPACT = (np.radians(30.0)) / (2 * np.pi * kinematics(1500.0, 32.94e-3, 8.7e-3, 7).ftf)


def start_node(*args):
    cmd = [sys.executable, "-m", "bearing_sim_ros.ros.node", "--ros-args", *args]
    return subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)


def stop(proc, timeout=10.0):
    if proc.poll() is None:
        proc.send_signal(signal.SIGTERM)
    try:
        out, err = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        proc.kill()
        out, err = proc.communicate()
        raise AssertionError("node did not stop on SIGTERM: " + err)
    return proc.returncode, out, err


def listen(tmp_path, seconds):
    out = tmp_path / "listen.npz"
    subprocess.run([sys.executable, str(LISTENER), str(out), str(seconds)], cwd=ROOT,
                   check=True, timeout=seconds + 60, capture_output=True)
    z = np.load(out)
    return {k: z[k] for k in z.files}


def check_stream(rec, rate):
    stamps, widths = rec["stamps"], rec["widths"]
    assert len(stamps) > 10
    # every sample once and in order: each block starts where the previous ended
    step = np.round(widths[:-1] * 1e9 / rate).astype(np.int64)  # int64: stamps are ~1.8e18
    assert np.max(np.abs(np.diff(stamps) - step)) <= 1, "gap, overlap or reordering"
    # the stamps are the exact rational sample times k / fs (to the nanosecond)
    info = json.loads(json.loads(str(rec["info"]))[-1])
    origin = info["segment_origin_ns"]
    rel = stamps - origin
    k0 = np.round(rel * rate / 1e9)
    assert np.all(np.abs(np.round(k0 * 1e9 / rate).astype(np.int64) - rel) <= 1)
    assert info["sample_rate_hz"] == rate
    assert info["channels"]["housing_accel"]["unit"] == "m/s^2"
    return info


@pytest.mark.parametrize("rate,seconds,executor", [(51200.0, 4.0, "events"),
                                                   (2e6, 4.0, "events"),
                                                   (51200.0, 4.0, "waitset")])
def test_stream_is_complete_and_aligned(tmp_path, rate, seconds, executor):
    # the node in either executor (node setting ``executor``, ros/runner.py)
    node = start_node("-p", f"daq_rate:={rate}", "-p", f"executor:={executor}")
    try:
        time.sleep(1.0)
        rec = listen(tmp_path, seconds)
    finally:
        code, _, err = stop(node)
    assert code == 0, err
    info = check_stream(rec, rate)
    n = rec["widths"].sum()
    assert n == rec["housing"].size == rec["n_lz"].size  # N_LZ travels in the same rows
    assert n > 0.8 * seconds * rate
    assert set(np.unique(rec["n_lz"])) <= {1, 2, 3}
    # impacts at BPFO, stamped where the physics puts them
    t = (rec["impact_t"] - info["segment_origin_ns"]) * 1e-9
    assert len(t) > 0.8 * seconds / PERIOD
    np.testing.assert_allclose(np.diff(t), PERIOD, atol=2e-9)
    phase = (t - FIRST_IMPACT) / PERIOD
    np.testing.assert_allclose(phase, np.round(phase), atol=1e-6)
    # and the waveform shows them: the largest sample of each ball pass is near its impact
    start_t = (rec["stamps"][0] - info["segment_origin_ns"]) * 1e-9
    ts = start_t + np.arange(n) / rate
    a = np.abs(rec["housing"])
    for ti in t[1:-1]:
        sel = (ts > ti - PERIOD / 2) & (ts < ti + PERIOD / 2)
        if sel.sum() > 100:
            assert 0 <= ts[sel][np.argmax(a[sel])] - ti < 1e-3


def test_bad_and_good_runtime_parameters(tmp_path):
    import rclpy
    from rcl_interfaces.msg import Parameter as ParamMsg
    from rcl_interfaces.msg import ParameterType, ParameterValue
    from rcl_interfaces.srv import SetParameters
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from sensor_msgs.msg import PointCloud2

    from bearing_sim_ros.ros.messages import decode_table, time_to_ns

    node = start_node("-p", "daq_rate:=12000.0")
    rclpy.init()
    me = rclpy.create_node("test_param_client")
    try:
        blocks, forces = [], []
        qos = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
        me.create_subscription(PointCloud2, "/bearing_sim/accel",
                               lambda m: blocks.append((time_to_ns(m.header.stamp), m.width)), qos)
        me.create_subscription(PointCloud2, "/bearing_sim/impacts",
                               lambda m: forces.append(float(decode_table(m)["force"][0])), qos)
        cli = me.create_client(SetParameters, "/bearing_sim/set_parameters")
        assert cli.wait_for_service(timeout_sec=20.0)

        def set_param(name, value):
            req = SetParameters.Request(parameters=[ParamMsg(name=name, value=ParameterValue(
                type=ParameterType.PARAMETER_DOUBLE, double_value=value))])
            return call_service(rclpy, me, cli, req).results[0]

        def spin(seconds):
            end = time.monotonic() + seconds
            while time.monotonic() < end:
                rclpy.spin_once(me, timeout_sec=0.05)

        spin(1.5)
        bad = set_param("radial_load", -5.0)
        assert not bad.successful and "radial_load" in bad.reason
        bad = set_param("defect.depth", 1e-5)
        assert not bad.successful and "critical depth" in bad.reason
        spin(1.0)
        n_before = len(forces)
        assert n_before > 20 and len(set(forces)) == 1  # unchanged: still 100 N
        good = set_param("radial_load", 1000.0)
        assert good.successful, good.reason
        n_set = len(forces)  # impacts that arrived while the call was answered are older
        spin(1.5)
    finally:
        me.destroy_node()
        rclpy.shutdown()
        code, _, err = stop(node)
    assert code == 0, err
    after = forces[n_set + 3:]
    assert after and min(after) > 2 * forces[0]  # the heavier load hits harder
    stamps = np.array([b[0] for b in blocks])
    widths = np.array([b[1] for b in blocks])
    step = np.round(widths[:-1] * 1e9 / 12000).astype(np.int64)
    assert np.max(np.abs(np.diff(stamps) - step)) <= 1


BAD_FILES = {"typo.yaml": "bearing_sim:\n  ros__parameters:\n    defect:\n      lenght: 0.001\n",
             "broken.yaml": "bearing_sim:\n  ros__parameters:\n    radial_load: [1, {a: 2}\n"}


@pytest.mark.parametrize("args,message", [
    (("-p", "radial_load:=-1.0"), "radial_load"),
    (("-p", "defect.depth:=0.00001"), "critical depth"),
    (("-p", "daq_rate:=100.0"), "daq_rate"),
    (("-p", "contact.calibration:=magic"), "contact.calibration"),
    (("-p", "lag_policy:=drop"), "lag_policy"),
    (("-p", "max_lag:=0.0"), "max_lag"),
    # names the node does not declare: refused with the closest valid one
    (("-p", "radial_lod:=500.0"), "did you mean radial_load"),
    (("--params-file", "{tmp}/typo.yaml"), "did you mean defect.length"),
    # a parameter file rcl cannot parse
    (("--params-file", "{tmp}/broken.yaml"), "parse params file"),
    (("--params-file", "{tmp}/missing.yaml"), "parse params file"),
])
def test_bad_startup_parameters_exit_2(tmp_path, args, message):
    for name, text in BAD_FILES.items():
        (tmp_path / name).write_text(text)
    args = [a.replace("{tmp}", str(tmp_path)) for a in args]
    # the one exit rule (errors.py): bad input is status 2, for the nodes as for the CLI
    node = start_node(*args)
    _, err = node.communicate(timeout=60)
    code = node.returncode
    assert code == 2
    assert message in err and "Traceback" not in err


def test_sigterm_and_sigint_stop_cleanly():
    """A signal once the node streams (its start line logged: a fixed sleep raced the start-up
    on a loaded machine, where the imports alone may take seconds) stops it with 0."""
    for sig in (signal.SIGTERM, signal.SIGINT):
        node = start_node()
        head, end = [], time.monotonic() + 60.0
        while time.monotonic() < end:
            line = node.stderr.readline()
            head.append(line)
            if not line or "bearing_sim:" in line:
                break
        assert "bearing_sim:" in head[-1], "".join(head)
        time.sleep(0.5)
        node.send_signal(sig)
        code, _, err = stop(node)
        assert code == 0, "".join(head) + err
        assert "stopping" in err


def _client_node(name):
    import rclpy
    rclpy.init()
    return rclpy, rclpy.create_node(name)


def _spin(rclpy, me, seconds, until=None):
    end = time.monotonic() + seconds
    while time.monotonic() < end and not (until and until()):
        rclpy.spin_once(me, timeout_sec=0.05)


def test_fast_mode_publishes_clock_and_params_file_scenario():
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    from rosgraph_msgs.msg import Clock
    from sensor_msgs.msg import PointCloud2
    from std_msgs.msg import String

    from bearing_sim_ros.ros.messages import time_to_ns

    node = start_node("--params-file", str(ROOT / "config/fig19_defect_1p9deg.yaml"),
                      "-p", "time_mode:=fast", "-p", "daq_rate:=12000.0")
    rclpy, me = _client_node("test_fast")
    clocks, stamps, info = [], [], []
    try:
        me.create_subscription(Clock, "/clock", lambda m: clocks.append(time_to_ns(m.clock)), 100)
        me.create_subscription(PointCloud2, "/bearing_sim/accel",
                               lambda m: stamps.append(time_to_ns(m.header.stamp)),
                               QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE))
        me.create_subscription(String, "/bearing_sim/stream_info", lambda m: info.append(m.data),
                               QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                                          durability=DurabilityPolicy.TRANSIENT_LOCAL))
        _spin(rclpy, me, 30.0, until=lambda: len(clocks) > 5)
        t0 = time.monotonic()
        c0 = clocks[-1]
        _spin(rclpy, me, 2.0)
        wall = time.monotonic() - t0
        simulated = (clocks[-1] - c0) * 1e-9
    finally:
        me.destroy_node()
        rclpy.shutdown()
        code, _, err = stop(node)
    assert code == 0, err
    assert simulated > 1.5 * wall  # faster than real time on the simulated timeline
    assert np.all(np.diff(clocks) > 0)
    # stamps on the simulated timeline from t = 0 (seconds to minutes), not the wall clock
    # (~1.8e18 ns); a late subscriber may join after some simulated seconds
    assert stamps[0] < 10**15 and clocks[-1] < 10**15
    meta = json.loads(info[-1])
    assert meta["scenario"] == "fig19_defect_1p9deg" and meta["time_mode"] == "fast"
    assert meta["parameters"]["defect.angle_deg"] == 1.9


def test_hardware_in_the_loop_inputs_and_services():
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from sensor_msgs.msg import PointCloud2
    from std_msgs.msg import Float64
    from std_srvs.srv import SetBool, Trigger

    from bearing_sim_ros.ros.messages import decode_table, time_to_ns

    node = start_node("-p", "daq_rate:=12000.0", "-p", "defect.enabled:=false")
    rclpy, me = _client_node("test_hil")
    blocks, impacts = [], []
    try:
        qos = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
        me.create_subscription(PointCloud2, "/bearing_sim/accel",
                               lambda m: blocks.append(time_to_ns(m.header.stamp)), qos)
        me.create_subscription(PointCloud2, "/bearing_sim/impacts", lambda m: impacts.append(
            (time_to_ns(m.header.stamp), float(decode_table(m)["force"][0]))), qos)
        load = me.create_publisher(Float64, "/bearing_sim/radial_load_cmd", 10)
        pause = me.create_client(SetBool, "/bearing_sim/pause")
        reset = me.create_client(Trigger, "/bearing_sim/reset")
        assert pause.wait_for_service(timeout_sec=20.0)

        def call(cli, req):
            return call_service(rclpy, me, cli, req)

        _spin(rclpy, me, 20.0, until=lambda: len(blocks) > 20)
        assert impacts == []  # healthy
        # defect onset through its parameter
        from rcl_interfaces.msg import Parameter as P
        from rcl_interfaces.msg import ParameterType, ParameterValue
        from rcl_interfaces.srv import SetParameters
        setp = me.create_client(SetParameters, "/bearing_sim/set_parameters")
        assert setp.wait_for_service(timeout_sec=10.0)
        on = ParameterValue(type=ParameterType.PARAMETER_BOOL, bool_value=True)
        res = call(setp, SetParameters.Request(parameters=[P(name="defect.enabled", value=on)]))
        assert res.results[0].successful
        _spin(rclpy, me, 20.0, until=lambda: len(impacts) > 30)
        assert len(impacts) > 30
        light = impacts[-1][1]
        # a load cell drives the radial load
        load.publish(Float64(data=800.0))
        _spin(rclpy, me, 20.0, until=lambda: impacts[-1][1] > 2 * light)
        assert impacts[-1][1] > 2 * light
        # pause: the stream stops; resume: it continues in a new segment
        assert call(pause, SetBool.Request(data=True)).success
        _spin(rclpy, me, 0.3)
        n_paused = len(blocks)
        _spin(rclpy, me, 0.7)
        assert len(blocks) == n_paused
        assert call(pause, SetBool.Request(data=False)).success
        _spin(rclpy, me, 0.5)
        assert len(blocks) > n_paused
        assert "segment" in call(reset, Trigger.Request()).message
        _spin(rclpy, me, 0.5)
    finally:
        me.destroy_node()
        rclpy.shutdown()
        code, _, err = stop(node)
    assert code == 0, err


def test_standstill_then_a_speed_command_from_a_rig(tmp_path):
    # a hardware-in-the-loop motor ramp starts at 0 rpm: the node streams finite samples at
    # standstill (no impacts), then follows ~/speed_rpm_cmd up; nothing non-finite anywhere
    import rclpy
    from std_msgs.msg import Float64

    node = start_node("-p", "speed_rpm:=0.0", "-p", "daq_rate:=12000.0")
    try:
        time.sleep(1.0)
        rec0 = listen(tmp_path, 1.5)
        rclpy.init()
        me = rclpy.create_node("test_speed_cmd")
        pub = me.create_publisher(Float64, "/bearing_sim/speed_rpm_cmd", 10)
        end = time.monotonic() + 20.0  # discovery can take a while on a loaded machine
        while time.monotonic() < end and pub.get_subscription_count() == 0:
            rclpy.spin_once(me, timeout_sec=0.05)
        assert pub.get_subscription_count() > 0
        for rpm in (0.5, 30.0, 1500.0, 1500.0, 1500.0):
            pub.publish(Float64(data=rpm))
            rclpy.spin_once(me, timeout_sec=0.3)
        me.destroy_node()
        rclpy.shutdown()
        time.sleep(1.0)
        rec1 = listen(tmp_path, 1.5)
    finally:
        code, _, err = stop(node)
    assert code == 0, err
    assert np.isfinite(rec0["housing"]).all() and len(rec0["impact_t"]) == 0
    assert np.abs(rec0["housing"]).max() < 1e-6  # at rest
    assert np.isfinite(rec1["housing"]).all() and len(rec1["impact_t"]) > 10


def test_parameters_the_ros_way():
    # an integer for a float parameter stays a float (`ros2 param set /bearing_sim
    # radial_load 200`); settings fixed while running are read-only in their descriptors
    import rclpy
    from rcl_interfaces.msg import Parameter as ParamMsg
    from rcl_interfaces.msg import ParameterType, ParameterValue
    from rcl_interfaces.srv import DescribeParameters, GetParameters, SetParameters

    node = start_node("-p", "daq_rate:=12000.0", "-p", "radial_load:=150")
    rclpy.init()
    me = rclpy.create_node("test_param_types")
    try:
        def call(srv_type, name, req):
            cli = me.create_client(srv_type, f"/bearing_sim/{name}")
            assert cli.wait_for_service(timeout_sec=20.0)
            return call_service(rclpy, me, cli, req)

        got = call(GetParameters, "get_parameters", GetParameters.Request(names=["radial_load"]))
        assert got.values[0].type == ParameterType.PARAMETER_DOUBLE  # -p ...:=150 (an int)
        assert got.values[0].double_value == 150.0
        as_int = ParameterValue(type=ParameterType.PARAMETER_INTEGER, integer_value=200)
        res = call(SetParameters, "set_parameters", SetParameters.Request(
            parameters=[ParamMsg(name="radial_load", value=as_int)]))
        assert res.results[0].successful, res.results[0].reason
        got = call(GetParameters, "get_parameters", GetParameters.Request(names=["radial_load"]))
        assert got.values[0].type == ParameterType.PARAMETER_DOUBLE
        assert got.values[0].double_value == 200.0
        desc = call(DescribeParameters, "describe_parameters", DescribeParameters.Request(
            names=["dt", "daq_rate", "chunk_period", "formulation", "radial_load"]))
        assert [d.read_only for d in desc.descriptors] == [True, True, True, True, False]
        res = call(SetParameters, "set_parameters", SetParameters.Request(
            parameters=[ParamMsg(name="dt", value=ParameterValue(
                type=ParameterType.PARAMETER_DOUBLE, double_value=1e-7))]))
        assert not res.results[0].successful and "read-only" in res.results[0].reason
    finally:
        me.destroy_node()
        rclpy.shutdown()
        code, _, err = stop(node)
    assert code == 0, err


def test_following_an_external_clock(tmp_path):
    # a co-simulation drives time through /clock: 1x, 2x, 0.5x, a stop, a jump back. The
    # node starts at the first clock it gets, stamps every sample on it, never repeats or
    # skips one (a clock that goes back makes it wait until the clock passes what it has
    # published), and keeps up with the clock within a chunk or two
    import rclpy
    from rosgraph_msgs.msg import Clock

    from bearing_sim_ros.ros.messages import ns_to_time

    node = start_node("-p", "use_sim_time:=true", "-p", "daq_rate:=12000.0")
    out = tmp_path / "clock.npz"
    listener = subprocess.Popen([sys.executable, str(LISTENER), str(out), "7.0"], cwd=ROOT,
                                stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    rclpy.init()
    me = rclpy.create_node("test_clock_source")
    pub = me.create_publisher(Clock, "/clock", 10)
    t_sim, published = 100.0, []
    try:
        end = time.monotonic() + 10
        while time.monotonic() < end and pub.get_subscription_count() < 1:
            time.sleep(0.05)
        time.sleep(1.0)
        for speed, wall in ((1.0, 1.5), (2.0, 1.0), (0.5, 1.0), (0.0, 0.5), (-0.3, 0.0),
                            (1.0, 2.0)):
            if wall == 0.0:  # a jump
                t_sim += speed
                pub.publish(Clock(clock=ns_to_time(int(t_sim * 1e9))))
                continue
            until = time.monotonic() + wall
            while time.monotonic() < until:
                t_sim += speed * 0.01
                pub.publish(Clock(clock=ns_to_time(int(round(t_sim * 1e9)))))
                published.append(t_sim)
                time.sleep(0.01)
        listener.wait(timeout=30)
    finally:
        me.destroy_node()
        rclpy.shutdown()
        code, _, err = stop(node)
    assert code == 0, err
    z = np.load(out)
    stamps, widths = z["stamps"], z["widths"]
    assert len(stamps) > 20
    step = np.round(widths[:-1] * 1e9 / 12000.0).astype(np.int64)
    assert np.max(np.abs(np.diff(stamps) - step)) <= 1  # every sample once, in order
    assert stamps[0] >= 100e9  # the stream starts on the external clock
    last_end = (stamps[-1] + widths[-1] * 1e9 / 12000.0) * 1e-9
    assert last_end <= max(published) + 0.01  # never ahead of the clock
    # and up to the clock's last time, within a chunk (20 ms) and the DAQ look-ahead
    assert last_end >= t_sim - 0.05


def test_preview_topics_for_foxglove_and_plotjuggler():
    # preview_rate 200 Hz: one Vector3Stamped per preview sample on ~/preview/accel and
    # ~/preview/peak, one per impact on ~/preview/impacts; none without the setting
    import rclpy
    from geometry_msgs.msg import Vector3Stamped
    from rclpy.qos import QoSProfile, ReliabilityPolicy

    node = start_node("-p", "preview_rate:=200.0", "-p", "daq_rate:=12000.0")
    rclpy.init()
    me = rclpy.create_node("test_preview")
    got = {"accel": [], "peak": [], "impacts": []}
    try:
        qos = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
        for name, box in got.items():
            me.create_subscription(Vector3Stamped, f"/bearing_sim/preview/{name}",
                                   lambda m, box=box: box.append(m), qos)
        end = time.monotonic() + 30
        while time.monotonic() < end and len(got["accel"]) < 400:
            rclpy.spin_once(me, timeout_sec=0.05)
    finally:
        me.destroy_node()
        rclpy.shutdown()
        code, _, err = stop(node)
    assert code == 0, err
    assert len(got["accel"]) >= 400 and len(got["peak"]) > 300 and len(got["impacts"]) > 50
    stamps = [m.header.stamp.sec * 10**9 + m.header.stamp.nanosec for m in got["accel"]]
    assert np.all(np.abs(np.diff(stamps) - 5_000_000) <= 1)  # 200 Hz on the sample timeline
    assert all(m.vector.x > 50 for m in got["impacts"])  # F_imp (N)


def test_a_wildcard_file_shared_by_the_three_nodes(tmp_path):
    # /** applies to every node: the recorder and the monitor let the simulator's names
    # through (and the simulator theirs), while a typo is still refused
    f = tmp_path / "shared.yaml"
    f.write_text("/**:\n  ros__parameters:\n    radial_load: 200.0\n    window: 0.5\n")
    env_args = ["--ros-args", "--params-file", str(f)]
    for module in ("bearing_sim_ros.ros.monitor_node", "bearing_sim_ros.ros.node"):
        proc = subprocess.Popen([sys.executable, "-m", module, *env_args], cwd=ROOT,
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        time.sleep(3.0)
        assert proc.poll() is None, proc.stderr.read()
        code, _, err = stop(proc)
        assert code == 0, err
    f.write_text("/**:\n  ros__parameters:\n    radial_lod: 200.0\n")
    proc = subprocess.Popen([sys.executable, "-m", "bearing_sim_ros.ros.monitor_node",
                             *env_args], cwd=ROOT, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 2 and "radial_lod" in err


def test_a_speed_command_ramps_at_the_configured_rate():
    # with ramp.speed_rate set, ~/speed_rpm_cmd ramps as a motor would: /diagnostics reports
    # the command as set and the speed in force moving towards it (100 rpm/s: 3 s to 1800)
    import rclpy
    from diagnostic_msgs.msg import DiagnosticArray
    from std_msgs.msg import Float64

    node = start_node("-p", "daq_rate:=12000.0", "-p", "ramp.speed_rate:=100.0")
    seen = []
    try:
        rclpy.init()
        me = rclpy.create_node("test_speed_ramp")
        pub = me.create_publisher(Float64, "/bearing_sim/speed_rpm_cmd", 10)
        me.create_subscription(DiagnosticArray, "/diagnostics", lambda m: seen.extend(
            {kv.key: kv.value for kv in s.values} for s in m.status
            if s.name.endswith("simulator")), 10)
        end = time.monotonic() + 20.0
        while time.monotonic() < end and pub.get_subscription_count() == 0:
            rclpy.spin_once(me, timeout_sec=0.05)
        pub.publish(Float64(data=1800.0))
        n0 = len(seen)
        end = time.monotonic() + 20.0
        while time.monotonic() < end and not any(
                float(v["speed_rpm"]) == 1800.0 for v in seen[n0:]):
            rclpy.spin_once(me, timeout_sec=0.1)
        end = time.monotonic() + 3.0
        while time.monotonic() < end:
            rclpy.spin_once(me, timeout_sec=0.1)
        me.destroy_node()
        rclpy.shutdown()
    finally:
        code, _, err = stop(node)
    assert code == 0, err
    after = [v for v in seen if float(v["speed_rpm"]) == 1800.0]
    assert after, seen[-1:]
    moving = [float(v["speed_rpm_in_force"]) for v in after]
    assert any(1500.0 < s < 1800.0 for s in moving), moving
    assert moving == sorted(moving)


def test_a_load_command_takes_effect_at_the_sample_of_its_arrival():
    # issue "Speed where users wait", item 6: the node first brings the stream up to now with
    # the load in force, then applies the command there, so no impact stamped before a
    # command was sent has its load's force (three loads, three distinct forces: a check of
    # causality without any timing margin), and the impacts after it take that force
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from sensor_msgs.msg import PointCloud2
    from std_msgs.msg import Float64

    from bearing_sim_ros.ros.messages import decode_table, time_to_ns

    node = start_node("-p", "daq_rate:=12000.0", "-p", "radial_load:=100.0")
    rclpy, me = _client_node("test_latency")
    impacts = []
    loads = (1000.0, 300.0, 600.0)
    sent = []
    try:
        qos = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
        me.create_subscription(PointCloud2, "/bearing_sim/impacts", lambda m: impacts.append(
            (time_to_ns(m.header.stamp), float(decode_table(m)["force"][0]))), qos)
        load = me.create_publisher(Float64, "/bearing_sim/radial_load_cmd", 10)
        _spin(rclpy, me, 30.0, until=lambda: len(impacts) > 20)
        for value in loads:  # each at a random point of a chunk
            _spin(rclpy, me, 0.137)
            sent.append(me.get_clock().now().nanoseconds)
            load.publish(Float64(data=value))
            _spin(rclpy, me, 1.5)
    finally:
        me.destroy_node()
        rclpy.shutdown()
        code, _, err = stop(node)
    assert code == 0, err
    stamps = np.array([s for s, _ in impacts])
    forces = np.array([f for _, f in impacts])
    light = forces[stamps < sent[0]]
    assert light.size > 10 and np.all(light == light[0])
    seen = {light[0]}
    for i, t in enumerate(sent):
        end = sent[i + 1] if i + 1 < len(sent) else stamps[-1] + 1
        window = forces[(stamps >= t) & (stamps < end)]
        assert window.size > 10
        new = window[-1]  # the command's load in force by the end of its window
        assert np.all(window[-3:] == new) and new not in seen, (i, window)
        assert not np.any(forces[stamps < t] == new), i  # nothing before the command
        seen.add(new)


def test_the_stream_starts_when_the_node_is_built(monkeypatch):
    # the first sample is stamped when the node is ready to run: building the simulator,
    # loading its kernels and rclpy's first log line (its /rosout publisher) took 0.1-0.5 s
    # before it, which the first chunk had to catch up ("behind the clock" at every start)
    import rclpy

    from bearing_sim_ros.ros import channel
    from bearing_sim_ros.ros.node import BearingSimNode

    built = {}
    init = channel.StreamChannel.__init__

    def record(self, *args, **kwargs):
        init(self, *args, **kwargs)
        built["ns"] = self._now_ns()

    monkeypatch.setattr(channel.StreamChannel, "__init__", record)
    rclpy.init()
    try:
        node = BearingSimNode()
        try:
            assert node.channel.stats["samples"] == 0
            assert node.stream.origin_ns >= built["ns"]  # after the channel, kernels loaded
        finally:
            node.destroy_node()
    finally:
        rclpy.shutdown()
