"""The monitor names the fault type from the envelope spectrum (monitor/diagnosis.py) on
every simulated case: the paper's bearing and the CWRU 6205, healthy, outer race, inner race,
rolling element, with 1 % slip and the sensor's noise on, through a recorded bag and
``bearing-sim analyze``."""

import pytest

from bearing_sim_ros.config.scenario import scenario_from_flat
from bearing_sim_ros.offline.analyze import analyze_bag, format_report
from bearing_sim_ros.offline.record import generate

CWRU = {"bearing.n_balls": 9, "bearing.ball_diameter": 7.94e-3,
        "bearing.pitch_diameter": 39.04e-3, "speed_rpm": 1797.0, "radial_load": 200.0}
REAL = {"sensor.enabled": True, "slip.std": 0.01, "slip.correlation_time": 0.05}
FAULTS = {"healthy": {"defect.enabled": False},
          "outer race": {},
          "inner race": {"defect.enabled": False, "inner_defect.enabled": True},
          "rolling element": {"defect.enabled": False, "ball_defect.enabled": True}}
BASES = {"paper 100 N": {}, "paper 1000 N": {"radial_load": 1000.0},
         "cwru 51.2 kHz": CWRU, "cwru 12 kHz": {**CWRU, "daq_rate": 12000.0}}


@pytest.mark.parametrize("base", sorted(BASES))
@pytest.mark.parametrize("fault", sorted(FAULTS))
def test_fault_type_is_named(tmp_path, base, fault):
    """2 s recorded, 2 s analysed: the fault type named is the one simulated, and the report
    prints its evidence (the lines and their ratios to the floor)."""
    sc = scenario_from_flat({**BASES[base], **REAL, **FAULTS[fault]})
    generate(tmp_path / "bag", sc, 2.0)
    report, analyzer, _ = analyze_bag(tmp_path / "bag", window=2.0)
    assert report.diagnosis.fault == fault, report.diagnosis.summary()
    assert report.values["fault_type"] == report.diagnosis.code
    text = format_report(report, analyzer)
    assert f"fault type: {fault.upper()}" in text
    if fault != "healthy":
        assert report.diagnosis.summary().startswith(fault)
