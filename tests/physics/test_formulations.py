"""The formulations (load paths and force laws of Eq. 30), standstill and the guard.

Figures and tolerances are stated per test; docs/model.md and docs/validation.md give the
readings and the numbers.
"""

import math

import numpy as np
import pytest

from bearing_sim_ros.errors import ParameterError
from bearing_sim_ros.monitor.analysis import amplitude_spectrum, dominant_line
from bearing_sim_ros.physics.derived import derive
from bearing_sim_ros.physics.kernels import equations
from bearing_sim_ros.physics.modes import natural_frequencies
from bearing_sim_ros.physics.parameters import ModelParameters, ball_mass
from bearing_sim_ros.physics.simulator import Simulator

PAPER_CAL = {"contact.calibration": "paper", "bearing.ball_mass": 0.0027}


def spectrum_peak(x: np.ndarray, dt: float, f_lo: float, f_hi: float) -> float:
    """Frequency of the strongest line of the Hann spectrum in (f_lo, f_hi)."""
    return dominant_line(*amplitude_spectrum(x, 1.0 / dt), f_hi, f_lo)


@pytest.mark.parametrize("form,channel,mode,band", [
    ("rig", "housing_accel", 0, (300, 3000)),       # housing on the balls: 0.84-1.2 kHz
    ("rig", "shaft_accel", 1, (3000, 10000)),
    ("grounded", "housing_accel", 1, (10000, 30000)),  # k_h / m_h: 16.6 kHz
    ("grounded", "shaft_accel", 0, (3000, 10000)),
    ("paper", "housing_accel", 1, (10000, 30000)),
])
@pytest.mark.parametrize("load", [100.0, 500.0, 1000.0])
def test_simulated_ringing_sits_at_the_natural_frequencies(form, channel, mode, band, load):
    # the computed undamped mode of the linearised structure (ball stiffness averaged over
    # one spacing) against the spectral peak of 0.2 s of the defective bearing at 1/dt;
    # 3 %: the varying compliance moves the ball stiffness by a few per cent, 5 Hz bins
    p = ModelParameters(formulation=form, radial_load=load)
    f_mode = natural_frequencies(derive(p))[mode]
    sim = Simulator(p, record="accel")
    sim.advance(0.02)
    c = sim.advance(0.2)
    assert spectrum_peak(getattr(c, channel), p.dt, *band) == pytest.approx(f_mode, rel=0.03)


def test_natural_frequencies_of_each_load_path():
    # rig: the housing hangs on the balls (0.84 kHz at 100 N); grounded and paper: the
    # housing's mode on k_h, sqrt(k_h/m_h)/2pi = 16.6 kHz (Table 1), barely moved by the balls
    f = {form: natural_frequencies(derive(ModelParameters(formulation=form)))
         for form in ("rig", "grounded", "paper")}
    assert f["rig"][0] == pytest.approx(837, rel=0.01)
    k_h = math.sqrt(1.451e10 / 1.335) / (2 * math.pi)
    assert f["grounded"][1] == pytest.approx(k_h, rel=0.01)
    assert f["paper"][1] == pytest.approx(k_h, rel=0.01)


@pytest.mark.parametrize("form", ["rig", "grounded", "paper"])
def test_every_formulation_starts_at_rest(form):
    # at standstill, healthy: the initial state is the formulation's static equilibrium
    p = ModelParameters(formulation=form, speed_rpm=0.0).with_updates({"defect.enabled": False})
    c = Simulator(p).advance(0.01)
    assert np.abs(c.housing_accel).max() < 1e-9 and np.abs(c.shaft_accel).max() < 1e-9
    assert np.ptp(c.housing_disp) < 1e-15


def test_grounded_load_passes_through_the_balls():
    # at rest the housing support carries F_r (x_h = F_r / k_h): all of it through the balls,
    # as Eq. 22 says; in the paper formulation k_h bypasses them (docs/model.md)
    for load in (100.0, 1000.0):
        p = ModelParameters(formulation="grounded", radial_load=load, speed_rpm=0.0)
        c = Simulator(p).advance(1e-3)
        assert c.housing_disp[-1] * 1.451e10 == pytest.approx(load, rel=1e-9)


def _rows(form, fimp, p=None):
    d = derive(p or ModelParameters(formulation=form))
    r = equations.rows(d.dynamics, 1e-6, 5e7, 500.0, fimp, 0.0)
    return np.array(equations.accel(r, 1e-7, 1e-3, -2e-6, 2e-3))


@pytest.mark.parametrize("form", ["rig", "grounded"])
def test_impact_is_an_internal_force(form):
    # momentum balance: F_imp acts between the rings through the ball, so
    # m_s da_s + m_h da_h = 0 (it changes no momentum of the pair; the supports do)
    da = _rows(form, 1000.0) - _rows(form, 0.0)
    m = np.array([0.375, 1.335])
    assert da[1] * m[1] == pytest.approx(1000.0, rel=1e-12)
    assert abs(float(m @ da)) < 1e-9


def test_paper_formulation_keeps_the_impact_on_the_housing():
    da = _rows("paper", 1000.0) - _rows("paper", 0.0)
    assert da[0] == 0.0 and da[1] * 1.335 == pytest.approx(1000.0, rel=1e-12)


def _peak(p, passes=2):
    sim = Simulator(p, record="accel")
    sim.advance(0.1)
    return float(np.abs(sim.advance(passes * sim.derived.kin.ball_pass_period).housing_accel).max())


def test_paper_formulation_reproduces_fig12_and_fig13():
    # Eq. 30 as printed with the paper's constants (healthy): Fig. 12, impulses grow with
    # load (0.317 / 1.53 / 2.69 m/s^2 at 100 / 500 / 1000 N, within 2 %); Fig. 13, about
    # independent of speed (2.33 - 2.77 m/s^2 over 500 - 2000 rpm at 1000 N: max/min 1.19
    # below 1.25, where the rig's omega^2 scaling gives 16)
    base = ModelParameters(formulation="paper").with_updates(
        {**PAPER_CAL, "defect.enabled": False})
    loads = [_peak(base.with_updates({"radial_load": f})) for f in (100.0, 500.0, 1000.0)]
    assert loads[0] < loads[1] < loads[2] and loads[2] > 5 * loads[0]
    assert loads == pytest.approx([0.317, 1.527, 2.686], rel=0.02)
    speeds = [_peak(base.with_updates({"radial_load": 1000.0, "speed_rpm": n}))
              for n in (500.0, 1000.0, 1500.0, 2000.0)]
    assert max(speeds) / min(speeds) < 1.25


def test_striking_velocity_with_omega_b_the_cage_speed():
    # Eq. 9-14 with omega_b = d theta/dt = omega_c (theta about the bearing centre, Eq. 4-8):
    # 0.6693 (paper constants) and 0.6875 m/s (Hertz) at 1000 N against Fig. 14's 0.6821
    for cal, v in (("paper", 0.6693), ("hertz", 0.6875)):
        p = ModelParameters(radial_load=1000.0).with_updates(
            {"contact.calibration": cal, "bearing.ball_mass": 0.0027})
        imp = derive(p).outer_race.impact
        assert imp.velocity == pytest.approx(v, abs=5e-4)
        assert imp.velocity == pytest.approx(0.6821, rel=0.025)


def test_ball_mass_follows_the_ball():
    # from the density (7830 kg/m^3, AISI 52100): Table 1's 8.7 mm ball 2.700 g (Table 1:
    # 2.7 g), the CWRU 6205's 7.94 mm ball 2.05 g
    assert ball_mass(ModelParameters()) == pytest.approx(0.0027, rel=2e-3)
    cwru = ModelParameters().with_updates({"bearing.ball_diameter": 7.94e-3,
                                           "bearing.pitch_diameter": 39.04e-3,
                                           "bearing.n_balls": 9})
    assert ball_mass(cwru) == pytest.approx(7830 * math.pi * 7.94e-3 ** 3 / 6, rel=1e-12)
    assert ball_mass(cwru.with_updates({"bearing.ball_mass": 0.003})) == 0.003


def test_paper_calibration_is_refused_for_another_geometry():
    with pytest.raises(ParameterError, match="'hertz'.*Table 1"):
        ModelParameters().with_updates({"contact.calibration": "paper",
                                        "bearing.ball_diameter": 7.94e-3})


@pytest.mark.parametrize("form", ["rig", "grounded", "paper"])
def test_every_speed_from_standstill_is_finite(form):
    # a motor ramp from 0 rpm: standstill (static load, no impacts), 0.5 rpm (every sample
    # was NaN before the film floor), then up to 1500 rpm and back down
    sim = Simulator(ModelParameters(formulation=form, speed_rpm=0.0), record="accel")
    chunks = [sim.advance(0.05)]
    assert len(chunks[0].impacts) == 0
    for rpm in (0.5, 30.0, 300.0, 1500.0, 0.0):
        sim.update({"speed_rpm": rpm})
        chunks.append(sim.advance(0.05))
    for c in chunks:
        assert np.isfinite(c.housing_accel).all() and np.isfinite(c.shaft_accel).all()
        assert c.nonfinite == 0
    assert len(chunks[4].impacts) >= 3  # 1500 rpm: BPFO 64 Hz over 50 ms


def test_a_diverging_integration_is_caught_and_restarted():
    # the guard behind "no non-finite sample is ever published": a state made NaN by hand
    sim = Simulator(ModelParameters())
    sim.advance(0.01)
    sim._state[1] = np.nan
    c = sim.advance(0.01)
    assert np.isfinite(c.housing_accel).all() and c.nonfinite > 0
    after = sim.advance(0.01)
    assert np.isfinite(after.housing_accel).all() and after.nonfinite == 0
    assert sim.nonfinite_steps == c.nonfinite


def test_the_guard_passes_huge_finite_samples_and_catches_one_nan():
    """The guard's one-pass test (a sum of squares) overflows for finite samples above
    1e154: those take its exact test and pass untouched; a single NaN among 2000 finite
    samples is caught and set to 0."""
    sim = Simulator(ModelParameters(), record="accel")
    out = sim._outputs(2000)
    out.a_s[:], out.a_h[:] = 1.0, -2.0
    out.a_s[7] = 1e200
    assert sim._guard(out) == 0 and out.a_s[7] == 1e200 and sim.nonfinite_steps == 0
    out.a_h[1234] = np.nan
    assert sim._guard(out) == 1 and out.a_h[1234] == 0.0 and out.a_s[7] == 1e200
    assert np.isfinite(out.a_h).all() and sim.nonfinite_steps == 1


def test_the_load_path_is_fixed_while_running():
    sim = Simulator(ModelParameters())
    sim.advance(0.001)
    with pytest.raises(ParameterError, match="formulation"):
        sim.update({"formulation": "grounded"})
    sim.update({"radial_load": 200.0})  # other changes still apply
