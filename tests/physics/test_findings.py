"""The qualitative findings of the paper's Sec. 3, as far as this model reproduces them.

Findings it does not reproduce (impulses growing with load, Fig. 12; magnitude
independent of speed, Fig. 13) are reported in docs/validation.md, and the
behaviour the model shows instead is tested here so that it cannot drift unseen.
"""

import numpy as np
import pytest

from bearing_sim_ros.physics.parameters import ModelParameters
from bearing_sim_ros.physics.simulator import Simulator

PAPER = ModelParameters().with_updates({"contact.calibration": "paper"})
HEALTHY = PAPER.with_updates({"defect.enabled": False})


def run(params, duration, settle=0.0, record="all"):
    sim = Simulator(params, record=record)
    if settle:
        sim.advance(settle)
    return sim, sim.advance(duration)


def test_healthy_bearing_has_impulses_at_bpfo():
    # Sec. 3.1 / Fig. 11: load redistribution at every N_LZ change, repeating at f_OR
    sim, c = run(HEALTHY, 0.1, settle=0.05)
    period = sim.derived.kin.ball_pass_period
    rises = c.t[1:][np.diff(c.n_lz.astype(int)) > 0]
    np.testing.assert_allclose(np.diff(rises), period, atol=2 * 5e-7)
    # the waveform repeats with the ball-pass period once the start-up has decayed
    n = int(round(period / 5e-7))
    a = c.housing_accel
    corr = np.corrcoef(a[:n], a[n:2 * n])[0, 1]
    assert corr > 0.99
    # and the impulses stand out of the ringing between them (peak / rms > 3)
    assert np.abs(a).max() > 3 * np.std(a)


def test_impulse_stronger_when_nlz_rises_than_when_it_falls():
    # Sec. 3.1.1, point 2 (100 N): the entry of a ball excites more than the exit
    sim, c = run(HEALTHY, 0.02, settle=0.05)
    d = np.diff(c.n_lz.astype(int))
    win = int(1e-3 / 5e-7)
    rise = np.flatnonzero(d > 0)[0]
    fall = np.flatnonzero(d < 0)[0]
    peak = lambda i: np.abs(c.housing_accel[i: i + win]).max()  # noqa: E731
    assert peak(rise) > 1.2 * peak(fall)


def test_healthy_magnitude_scales_with_speed_squared():
    # NOT the paper's Fig. 13 (magnitude independent of speed): in this model the
    # varying-compliance excitation is the curvature of the quasi-static approach
    # x_q(omega_c t), so accelerations scale with omega_c^2 (docs/validation.md).
    peaks = []
    for rpm in (1000.0, 2000.0):
        _, c = run(HEALTHY.with_updates({"radial_load": 1000.0, "speed_rpm": rpm}), 0.1,
                   settle=0.1, record="accel")
        peaks.append(np.abs(c.housing_accel).max())
    assert 2.5 < peaks[1] / peaks[0] < 5.5


def test_squeeze_damping_drops_while_ball_in_defect():
    # Fig. 15b: the ball in the defect unloads, so its squeeze-film damping falls
    sim, c = run(PAPER, 0.06)
    m = sim.derived
    o = m.outer_race
    entry = (o.center - o.geometry.theta_d / 2 + 3 * m.spacing) / m.kin.cage_speed
    centre = entry + m.outer_race.geometry.theta_d / 2 / m.kin.cage_speed
    before = c.squeeze_damping[(c.t > entry - 2e-4) & (c.t < entry)].mean()
    inside = c.squeeze_damping[(c.t > entry) & (c.t < centre)].min()
    assert inside < 0.8 * before


def test_defect_at_1p9_deg_stronger_than_at_30_deg():
    # Fig. 19: at 1.9 deg the impact happens with one loaded ball, far stronger
    peaks = {}
    for angle in (30.0, 1.9):
        _, c = run(PAPER.with_updates({"defect.angle_deg": angle}), 0.1, settle=0.02,
                   record="accel")
        peaks[angle] = np.abs(c.housing_accel).max()
    assert peaks[1.9] > 1.5 * peaks[30.0]


def test_defect_outside_load_zone_behaves_as_healthy():
    # assumption 6: outside the load zone the balls carry no load, the defect no effect
    _, a = run(PAPER.with_updates({"defect.angle_deg": 180.0}), 0.05)
    _, b = run(HEALTHY, 0.05)
    assert len(a.impacts) == 0
    np.testing.assert_array_equal(a.housing_accel, b.housing_accel)


@pytest.mark.parametrize("load", [100.0, 1000.0])
def test_defect_impulse_dominates_healthy_level(load):
    # Reported in docs/validation.md: the defect impulse is two to three orders of
    # magnitude above the varying-compliance impulses, not "comparable" (Sec. 3.2)
    _, h = run(HEALTHY.with_updates({"radial_load": load}), 0.05, settle=0.02, record="accel")
    _, d = run(PAPER.with_updates({"radial_load": load}), 0.05, settle=0.02, record="accel")
    assert np.abs(d.housing_accel).max() > 50 * np.abs(h.housing_accel).max()
