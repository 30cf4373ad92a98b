"""Parameter validation: errors name the field, the value and the valid range."""

import pytest

from bearing_sim_ros.errors import DefectModelError, ParameterError, UnknownParameterError
from bearing_sim_ros.physics.parameters import ModelParameters, from_flat, parameter_specs


def test_defaults_are_table1_and_table2():
    p = ModelParameters()
    assert (p.bearing.pitch_diameter, p.bearing.ball_diameter, p.bearing.n_balls) == (
        32.94e-3, 8.7e-3, 7)
    assert p.bearing.clearance == 10e-6 and p.speed_rpm == 1500 and p.radial_load == 100
    assert p.structure.shaft_mass == pytest.approx(0.375)
    assert p.structure.housing_mass == pytest.approx(1.335)
    assert (p.defect.angle_deg, p.defect.length, p.defect.edge_radius) == (30, 1e-3, 1e-5)
    assert p.dt == 5e-7


def test_every_parameter_has_a_spec_and_default_source():
    names = [e.name for e in parameter_specs()]
    for fixed in ("speed_rpm", "radial_load", "defect.enabled", "defect.angle_deg",
                  "defect.length", "defect.depth", "dt"):
        assert fixed in names
    for e in parameter_specs():
        assert e.spec.description
        if e.spec.minimum is not None:
            assert e.spec.minimum <= e.default <= e.spec.maximum


def test_round_trip_flat():
    p = ModelParameters().with_updates({"radial_load": 500, "defect.angle_deg": 1.9})
    assert from_flat(p.to_flat()) == p
    assert p.radial_load == 500.0 and isinstance(p.radial_load, float)


@pytest.mark.parametrize("name,value,fragment", [
    ("radial_load", -10.0, "(0, 1e+06] N"),
    ("speed_rpm", -1.0, "[0, 20000] rpm"),
    ("dt", 5e-6, "[1e-09, 2e-06] s"),
    ("bearing.n_balls", 2.5, "number"),
    ("contact.calibration", "magic", "'hertz', 'paper'"),
])
def test_out_of_range_message(name, value, fragment):
    with pytest.raises(ParameterError) as info:
        ModelParameters().with_updates({name: value})
    text = str(info.value)
    assert name in text and repr(value) in text and fragment in text


def test_ball_larger_than_pitch_circle():
    with pytest.raises(ParameterError, match="bearing.ball_diameter"):
        ModelParameters().with_updates({"bearing.ball_diameter": 20e-3})


def test_shallow_defect_is_multi_impact_regime():
    # Eq. 3: a 1 mm defect with r_d = 0.01 mm has a critical depth of ~0.030 mm
    with pytest.raises(DefectModelError, match="critical depth 2.99.*e-05 m"):
        ModelParameters().with_updates({"defect.depth": 20e-6})
    ModelParameters().with_updates({"defect.depth": 31e-6})  # just above: valid
    # a disabled defect is not checked
    ModelParameters().with_updates({"defect.depth": 20e-6, "defect.enabled": False})


def test_defect_longer_than_ball():
    with pytest.raises(DefectModelError, match="defect.length"):
        ModelParameters().with_updates({"defect.length": 9e-3, "defect.depth": 5e-3})


def test_unknown_parameter_suggests():
    with pytest.raises(UnknownParameterError, match="did you mean radial_load"):
        ModelParameters().with_updates({"radial_laod": 1.0})


def test_frozen():
    with pytest.raises(AttributeError):
        ModelParameters().speed_rpm = 3.0  # type: ignore[misc]
