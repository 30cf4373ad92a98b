"""Scenario loading: one loader for the CLI and the node, every group validated."""

import subprocess
import sys

import pytest

from bearing_sim_ros.config.scenario import all_entries, load_scenario, scenario_from_flat
from bearing_sim_ros.config.settings import MonitorSettings, NodeSettings, RecorderSettings
from bearing_sim_ros.errors import ParameterError, UnknownParameterError


def test_files_and_assignments_fill_the_three_groups(tmp_path):
    f = tmp_path / "s.yaml"
    f.write_text("bearing_sim:\n  ros__parameters:\n    radial_load: 250.0\n"
                 "    daq_rate: 12000.0\n    chunk_period: 0.05\n    defect: {angle_deg: 10.0}\n")
    s = load_scenario([str(f)], ["speed_rpm=1000", "scenario=mine"])
    assert (s.model.radial_load, s.model.speed_rpm, s.model.defect.angle_deg) == (250.0, 1000.0,
                                                                                  10.0)
    assert s.daq.daq_rate == 12000.0
    assert (s.node.chunk_period, s.node.scenario) == (0.05, "mine")
    assert set(s.to_flat()) == {e.name for _, e in all_entries()}


def test_unknown_name_names_the_closest_valid_one():
    with pytest.raises(UnknownParameterError, match="did you mean radial_load"):
        scenario_from_flat({"radial_lod": 500.0})
    with pytest.raises(UnknownParameterError, match="defect.length"):
        scenario_from_flat({"defect.lenght": 1e-3})


@pytest.mark.parametrize("name,value", [("max_block_samples", -5), ("max_block_samples", 0),
                                        ("chunk_period", "abc"), ("chunk_period", float("nan")),
                                        ("chunk_period", 0.0), ("time_mode", "warp"),
                                        ("reliable", "maybe"), ("qos_depth", -1)])
def test_node_settings_are_validated_for_every_command(name, value):
    # the node and `bearing-sim record` share this validation (issue: record never checked)
    with pytest.raises(ParameterError, match=name):
        scenario_from_flat({name: value})


def test_settings_classes_have_specs_for_every_field():
    for cls in (NodeSettings, RecorderSettings, MonitorSettings):
        cls()  # defaults are valid
    assert MonitorSettings(band_low=100.0, band_high=2000.0).band == (100.0, 2000.0)
    assert MonitorSettings().band is None
    assert RecorderSettings(topics=("/a", "/b")).topics == ("/a", "/b")
    with pytest.raises(ParameterError, match="compression"):
        RecorderSettings(compression="zip")


def test_loading_parameters_does_not_load_the_compiled_kernels():
    code = ("import sys, bearing_sim_ros.config, bearing_sim_ros.physics; "
            "bearing_sim_ros.config.load_scenario([], ['radial_load=5']); "
            "print('numba' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_parameter_files_read_as_rcl_reads_them(tmp_path):
    # what rcl accepts: /** wildcards, namespaced node names, use_sim_time and rclpy's QoS
    # overrides (ignored offline)
    f = tmp_path / "ros.yaml"
    f.write_text("/**:\n  ros__parameters:\n    use_sim_time: true\n    radial_load: 300.0\n"
                 "/plant/bearing_sim:\n  ros__parameters:\n    speed_rpm: 900.0\n"
                 "/**/bearing_sim:\n  ros__parameters:\n    daq_rate: 12000.0\n"
                 "    qos_overrides:\n      /bearing_sim/accel:\n        publisher:\n"
                 "          reliability: best_effort\n"
                 "other_node:\n  ros__parameters:\n    radial_load: 1.0\n")
    s = load_scenario([str(f)])
    assert (s.model.radial_load, s.model.speed_rpm, s.daq.daq_rate) == (300.0, 900.0, 12000.0)
