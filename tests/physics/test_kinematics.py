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
