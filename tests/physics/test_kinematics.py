"""Kinematics against Table 1 and Sec. 3.1."""

import pytest

from bearing_sim_ros.physics.kinematics import kinematics


def test_bpfo_and_ball_spacing_period_table1():
    # Table 1: BPFO (theoretical) 64.38 Hz at 1500 rpm; Sec. 3.1: 0.01553 s per spacing
    k = kinematics(1500.0, 32.94e-3, 8.7e-3, 7)
    assert k.bpfo == pytest.approx(64.38, abs=0.015)
    assert k.ball_pass_period == pytest.approx(0.01553, abs=5e-6)
    # Table 1 ratio f_OR / f_s = 2.576
    assert k.bpfo / k.shaft_hz == pytest.approx(2.576, abs=5e-4)


def test_frequencies_scale_with_speed():
    a, b = kinematics(1000.0, 32.94e-3, 8.7e-3, 7), kinematics(2000.0, 32.94e-3, 8.7e-3, 7)
    for name in ("ftf", "bpfo", "bpfi", "bsf", "cage_speed", "rolling_speed"):
        assert getattr(b, name) == pytest.approx(2 * getattr(a, name), rel=1e-12)
    # BPFO + BPFI = Z f_s for a radial bearing
    assert a.bpfo + a.bpfi == pytest.approx(7 * a.shaft_hz, rel=1e-12)


def test_the_cwru_rig_across_its_motor_loads_follows_the_speed():
    """The CWRU rig at 1797, 1772, 1750 and 1730 rpm (0-3 hp of motor load, the data's
    README; docs/model.md "Speed and the motor's load"): setting speed_rpm alone moves every
    fault frequency in proportion (to 1e-12), the unbalance's force as the speed squared (to
    1e-12), the striking velocity of the 0.007 in outer-race fault down with the speed (by
    0.8-1 times its relative change: the cage's speed through Eq. 9-14) and its force by under
    2 % (1 % here), and leaves the radial load, the clearance and the film's load as they are (the
    model has no path by which the motor's torque loads the bearing)."""
    from pathlib import Path

    from bearing_sim_ros.config.scenario import load_scenario
    from bearing_sim_ros.physics.derived import derive

    cfg = Path(__file__).resolve().parents[2] / "config" / "cwru_6205_outer_race.yaml"
    base = load_scenario([str(cfg)], ["contact.impact_load=paper"]).model  # Eq. 16's v_0
    rows = []
    for rpm in (1797.0, 1772.0, 1750.0, 1730.0):
        d = derive(base.with_updates({"speed_rpm": rpm}))
        imp = d.faults[0].impacts_at[0]
        f1 = abs(complex(d.dynamics.f1_re, d.dynamics.f1_im))
        rows.append((rpm, d.kin, imp, d.params.radial_load, d.film_load, f1))
    (r0, k0, i0, load0, film0, f0) = rows[0]
    for rpm, kin, imp, load, film, f1 in rows[1:]:
        s = rpm / r0
        for name in ("shaft_hz", "ftf", "bpfo", "bpfi", "bsf"):
            assert getattr(kin, name) == pytest.approx(getattr(k0, name) * s, rel=1e-12)
        assert load == load0 and film == film0
        assert f1 == pytest.approx(f0 * s * s, rel=1e-12) and f0 > 0.0
    v = [r[2].velocity for r in rows]
    assert all(a > b for a, b in zip(v, v[1:]))
    # about in proportion to the speed (v_0 is mostly omega_b R_b at this size, Eq. 9)
    assert 0.8 < ((v[0] - v[3]) / v[0]) / ((1797.0 - 1730.0) / 1797.0) < 1.0
    forces = [r[2].force for r in rows]
    assert max(forces) / min(forces) < 1.02
