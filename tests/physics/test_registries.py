"""The registries of formulations and faults, and what each member declares."""

import pytest

from bearing_sim_ros.physics import formulations, parameters
from bearing_sim_ros.physics.derived import derive
from bearing_sim_ros.physics.faults import REGISTRY as FAULTS
from bearing_sim_ros.physics.simulator import METHODS, Simulator


def test_formulation_parameter_lists_the_registry():
    assert tuple(formulations.REGISTRY) == parameters.FORMULATIONS
    codes = [f.code for f in formulations.REGISTRY.values()]
    assert len(set(codes)) == len(codes)
    with pytest.raises(Exception, match="formulation"):
        parameters.ModelParameters(formulation="nope")


@pytest.mark.parametrize("name", list(formulations.REGISTRY))
def test_every_formulation_runs_every_method_it_declares(name):
    f = formulations.get(name)
    p = parameters.ModelParameters(formulation=name)
    for method in METHODS:
        if method in f.supports:
            c = Simulator(p, method=method).advance(0.002)
            assert len(c) == 4000


def test_outer_race_is_a_registered_fault_and_derives_from_the_defect_group():
    assert "outer_race" in FAULTS
    d = derive(parameters.ModelParameters())
    assert [f.name for f in d.faults] == ["outer_race"]
    assert d.outer_race.crossing_time > 0
    healthy = derive(parameters.ModelParameters().with_updates({"defect.enabled": False}))
    assert healthy.faults == () and healthy.outer_race is None
