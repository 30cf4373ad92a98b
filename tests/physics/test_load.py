"""Quasi-static load distribution, Eq. 20-22, and the load zone of Fig. 10c."""

import math

import numpy as np
import pytest
from scipy import optimize

from bearing_sim_ros.physics.derived import PAPER_KN, derive
from bearing_sim_ros.physics.load import distribute, n_lz_switches
from bearing_sim_ros.physics.parameters import ModelParameters

HEALTHY = ModelParameters().with_updates({"defect.enabled": False})


def eq22_direct(model, psi):
    """Independent solve of Eq. 22 with scipy: x such that sum F_i cos psi_i = F_r."""
    k = model.bearing
    ang = psi + np.arange(k.n_balls) * k.spacing
    c = np.cos(ang)

    def total(x):
        d = np.clip(x * c - k.offset, 0.0, None)
        return np.sum(np.where(c > 0, k.kn * d ** 1.5 * c, 0.0)) - k.radial_load

    x = optimize.brentq(total, k.offset, 1e-3, xtol=1e-20, rtol=1e-15)
    return x, np.where(c > 0, k.kn * np.clip(x * c - k.offset, 0, None) ** 1.5, 0.0)


@pytest.mark.parametrize("load", [10.0, 100.0, 1000.0, 5000.0])
@pytest.mark.parametrize("psi", [0.0, 0.2, 0.45, 0.8])
def test_forces_balance_load_and_match_direct_solve(load, psi):
    m = derive(HEALTHY.with_updates({"radial_load": load}))
    ld = distribute(m, psi)
    # Eq. 22: the ball forces balance F_r along the load line
    assert ld.load_line_sum == pytest.approx(load, rel=1e-10)
    x, forces = eq22_direct(m, psi)
    assert ld.approach == pytest.approx(x, rel=1e-10)
    np.testing.assert_allclose(ld.forces, forces, rtol=1e-8, atol=1e-9 * load)


def test_load_zone_half_angle_eq22():
    m = derive(HEALTHY)
    ld = distribute(m, 0.3)
    # psi_LZ = acos(o / x): a ball at psi_LZ touches with zero deflection
    assert ld.approach * math.cos(ld.half_angle) == pytest.approx(m.offset, rel=1e-12)
    loaded = np.abs(ld.angles[ld.forces > 0])
    assert np.all(loaded < ld.half_angle)


def test_fig10c_paper_calibration():
    # Fig. 10c (100 N, 1500 rpm): N_LZ 1 -> 2 at psi = 0.29638 rad, 2 -> 1 near 0.6 rad.
    m = derive(HEALTHY.with_updates({"contact.calibration": "paper"}))
    assert m.kn == PAPER_KN
    sw = n_lz_switches(m)
    assert [(a, b) for _, a, b in sw] == [(1, 2), (2, 1)]
    assert sw[0][0] == pytest.approx(0.29638, abs=2e-5)
    assert sw[1][0] == pytest.approx(0.60, abs=0.01)


def test_fig10c_with_hertz_constants_differs():
    # Reported in docs/validation.md: Hertz constants (K_n ~ 1e10) switch between 3 and 2.
    m = derive(HEALTHY)
    sw = n_lz_switches(m)
    assert [(a, b) for _, a, b in sw] == [(3, 2), (2, 3)]


def test_more_load_more_balls():
    counts = [max(distribute(derive(HEALTHY.with_updates({"radial_load": f})), p).n_lz
                  for p in np.linspace(0, 0.9, 10)) for f in (10.0, 1000.0, 20000.0)]
    assert counts[0] <= counts[1] <= counts[2] and counts[0] < counts[2]


def test_paper_constant_is_the_fit_of_fig10c():
    # PAPER_KN is not typed in from elsewhere: it is what fitting Fig. 10c's 0.29638 rad gives
    from bearing_sim_ros.physics.load import fit_load_deflection_constant

    def model_for(kn):
        return derive(HEALTHY.with_updates({"contact.load_deflection_constant": kn}))

    kn = fit_load_deflection_constant(model_for, 0.29638, bracket=(5e10, 5e11))
    assert kn == pytest.approx(PAPER_KN, rel=1e-4)
