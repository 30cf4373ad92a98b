"""bearing_monitor in its own process against the live bearing_sim node."""

import signal
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(Path(__file__).resolve().parent))
from services import call as call_service  # noqa: E402


def test_monitor_publishes_diagnostics_and_indicators():
    """The monitor node, given the CWRU rig's rules file (config/monitor/cwru_6205.yaml: the
    parameters `bearing-sim analyze --monitor` reads) and a window on the command line,
    holds those rules as its parameters and names the default scenario's fault."""
    import rclpy
    from diagnostic_msgs.msg import DiagnosticArray
    from rcl_interfaces.srv import GetParameters
    from std_msgs.msg import Float64MultiArray

    from bearing_sim_ros.config.settings import monitor_settings_of

    rules = ROOT / "config" / "monitor" / "cwru_6205.yaml"
    want = monitor_settings_of("--params-file", [str(rules)])

    procs = [subprocess.Popen([sys.executable, "-m", mod, "--ros-args", *args], cwd=ROOT,
                              stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
             for mod, args in (("bearing_sim_ros.ros.node", ["-p", "daq_rate:=25600.0"]),
                               ("bearing_sim_ros.ros.monitor_node",
                                ["--params-file", str(rules), "-p", "window:=0.5"]))]
    rclpy.init()
    me = rclpy.create_node("test_monitor_listener")
    statuses, indicators = [], []
    try:
        me.create_subscription(DiagnosticArray, "/diagnostics", lambda m: statuses.extend(
            s for s in m.status if s.name.startswith("bearing_monitor")), 10)
        me.create_subscription(Float64MultiArray, "/bearing_monitor/indicators",
                               indicators.append, 10)
        end = time.monotonic() + 40
        while time.monotonic() < end and not (len(indicators) > 6 and len(statuses) > 6):
            rclpy.spin_once(me, timeout_sec=0.1)
        client = me.create_client(GetParameters, "/bearing_monitor/get_parameters")
        assert client.wait_for_service(timeout_sec=10)
        names = ["line_outer", "line_inner", "line_ball", "strong_outer", "window"]
        held = [v.double_value for v in
                call_service(rclpy, me, client, GetParameters.Request(names=names)).values]
    finally:
        me.destroy_node()
        rclpy.shutdown()
        for p in procs:
            p.send_signal(signal.SIGTERM)
        codes = []
        for p in procs:  # a process that does not stop is killed, not left running
            try:
                codes.append(p.wait(timeout=30))
            except subprocess.TimeoutExpired:
                p.kill()
                codes.append(f"no exit 30 s after SIGTERM: {p.communicate()[1][-2000:]}")
    assert codes == [0, 0]
    assert held == [want.line_outer, want.line_inner, want.line_ball, want.strong_outer, 0.5]
    last = statuses[-1]
    text = {kv.key: kv.value for kv in last.values}
    values = {k: float(v) for k, v in text.items() if k != "fault"}
    assert last.level == b"\x02"  # the default scenario has the defect: ERROR
    # the fault type named, with its evidence (monitor/diagnosis.py)
    assert text["fault"].startswith("outer race: BPFO") and values["fault_type"] == 1.0
    # kurtosis ~10 at 25.6 kHz in the rig (the impact force between the rings, issue 10)
    assert values["impulses_defect"] > 10 and values["kurtosis"] > 5
    labels = [d.label for d in indicators[-1].layout.dim]
    assert "env_bpfo_1x" in labels and len(indicators[-1].data) == len(labels)
