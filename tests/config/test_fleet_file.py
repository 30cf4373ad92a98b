"""Fleet files (config/fleet.py): several bearings, each a validated scenario; errors name
the bearing and what is wrong."""

from pathlib import Path

import pytest

from bearing_sim_ros.config.fleet import load_fleet
from bearing_sim_ros.errors import ConfigFileError

ROOT = Path(__file__).resolve().parents[2]


def test_the_example_fleet():
    fleet = load_fleet(ROOT / "config" / "fleets" / "example.yaml")
    assert [m.name for m in fleet] == ["pump_de", "pump_nde", "fan"]
    assert [m.fqn for m in fleet][0] == "/pump_de/bearing_sim"
    pump, nde, fan = (m.scenario for m in fleet)
    assert pump.model.speed_rpm == 1480.0 and pump.daq.daq_rate == 25600.0
    assert nde.model.inner_defect.enabled and not nde.model.defect.enabled
    assert fan.model.radial_load == 300.0 and fan.daq.daq_rate == 12800.0


@pytest.mark.parametrize("text,culprit", [
    ("bearings: {}\n", "at least one bearing"),
    ("bearings:\n  9pump: {}\n", "'9pump' is not a ROS name"),
    ("bearings:\n  a: {sets: {}}\n", "bearing a: expected 'params'"),
    ("bearings:\n  a: {set: {speed_rmp: 1.0}}\n", "bearing a: .*speed_rmp"),
    ("bearings:\n  a: {set: {radial_load: -5.0}}\n", "bearing a: .*radial_load"),
    ("bearings:\n  a: {params: [missing.yaml]}\n", "bearing a: cannot read parameter file"),
    ("bearings:\n  a: {set: {time_mode: fast}}\n", "a fleet runs in real time"),
    ("bearings: [\n", "not YAML"),
])
def test_bad_fleet_files(tmp_path, text, culprit):
    f = tmp_path / "fleet.yaml"
    f.write_text(text)
    with pytest.raises(ConfigFileError, match=culprit):
        load_fleet(f)
