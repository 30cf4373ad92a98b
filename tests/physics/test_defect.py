"""Defect geometry (Eq. 1-3), ball sink (Eq. 23-29) and impact (Eq. 9-16, Fig. 14)."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from bearing_sim_ros.physics.derived import PAPER_KN_EDGE, derive
from bearing_sim_ros.physics.faults.sink import sink_depth as _sink
from bearing_sim_ros.physics.geometry import OUTER
from bearing_sim_ros.physics.geometry import defect_geometry as _geometry
from bearing_sim_ros.physics.parameters import ModelParameters, ball_mass, critical_depth

RB, RO = 4.35e-3, (32.94e-3 + 8.7e-3) / 2


def defect_geometry(d, ro, length, r):
    return _geometry(OUTER, 2 * ro - d, d, length, r)


def sink_depth(rel, theta_d, s_t, ratio, radius):
    """The outer race's sink, Eq. 23-24 as printed (no race term)."""
    return _sink(rel, theta_d, s_t, ratio, radius, 0.0)


def test_eq1_eq3_geometry():
    g = defect_geometry(8.7e-3, RO, 1e-3, 1e-5)
    # Eq. 1: sin eta_s = (a_d/2 + r_d) / (R_b + r_d)
    assert math.sin(g.eta) == pytest.approx(0.51e-3 / 4.36e-3, rel=1e-12)
    # at the centre Eq. 24 gives beta = eta: (R_o + r_d) sin(theta_d/2) = a_d/2 + r_d
    assert g.sink_ratio * math.sin(g.theta_d / 2) == pytest.approx(math.sin(g.eta), rel=1e-12)
    # Eq. 3 critical depth, R_b (1 - cos eta) ~ 29.9 um; Eq. 23 adds r_d
    assert RB * (1 - math.cos(g.eta)) == pytest.approx(29.87e-6, rel=1e-3)
    assert critical_depth(8.7e-3, 1e-3, 1e-5) == pytest.approx(g.max_sink, rel=1e-12)


def test_sink_profile_eq23_29():
    g = defect_geometry(8.7e-3, RO, 1e-3, 1e-5)
    s_t = 8.0
    rel = np.linspace(0, g.theta_d * 0.999999, 2001)
    h = np.array([sink_depth(r, g.theta_d, s_t, g.sink_ratio, g.sink_radius) for r in rel])
    assert h[0] == 0.0 and np.all(h >= 0)
    # deepest at the centre, equal to (R_b + r_d)(1 - cos eta)
    i_max = int(np.argmax(h))
    assert rel[i_max] == pytest.approx(g.theta_d / 2, abs=g.theta_d / 1000)
    assert h.max() == pytest.approx(g.max_sink, rel=1e-4)
    # Eq. 29: the entry half follows sinh(s t)/sinh(s T); at t = T/2 theta is far below half
    half = sink_depth(g.theta_d / 4, g.theta_d, s_t, g.sink_ratio, g.sink_radius)
    theta = g.theta_d / 2 * math.sinh(s_t / 2) / math.sinh(s_t)
    beta = math.asin(g.sink_ratio * math.sin(theta))
    assert half == pytest.approx((1 - math.cos(beta)) * g.sink_radius, rel=1e-10)
    # exit half is geometric and monotone; outside the defect nothing
    assert np.all(np.diff(h[i_max + 1:]) <= 0)
    assert sink_depth(g.theta_d, g.theta_d, s_t, g.sink_ratio, g.sink_radius) == 0.0
    # an unloaded ball (s_t = 0) does not follow the defect (docs/model.md)
    assert sink_depth(g.theta_d / 2, g.theta_d, 0.0, g.sink_ratio, g.sink_radius) == 0.0


def _impact(**upd):
    return derive(ModelParameters().with_updates(upd)).outer_race.impact


def test_eq16_root_and_eq15_energy():
    imp = _impact(radial_load=1000.0)
    m = derive(ModelParameters().with_updates({"radial_load": 1000.0}))
    eta, mb = m.outer_race.geometry.eta, ball_mass(m.params)
    a = 10 * imp.contact_force * math.cos(eta) / (7 * mb)
    b = 4 * m.kn_edge / (7 * mb)
    residual = imp.velocity ** 2 + a * imp.x_cmax - b * imp.x_cmax ** 2.5
    assert abs(residual) < 1e-9 * imp.velocity ** 2
    assert imp.force == pytest.approx(m.kn_edge * imp.x_cmax ** 1.5, rel=1e-12)
    # Eq. 10 integrated as an ODE reaches x_c,max when the velocity vanishes, at t_c
    def rhs(t, y):
        return [y[1], (imp.contact_force * math.cos(eta) - m.kn_edge * max(y[0], 0) ** 1.5)
                / (1.4 * mb)]

    stop = lambda t, y: y[1]  # noqa: E731
    stop.terminal, stop.direction = True, -1
    sol = solve_ivp(rhs, (0, 1e-3), [0.0, imp.velocity], events=stop, rtol=1e-11, atol=1e-16,
                    max_step=1e-7)
    assert sol.y_events[0][0][0] == pytest.approx(imp.x_cmax, rel=1e-6)
    assert sol.t_events[0][0] == pytest.approx(imp.duration / 2, rel=1e-4)


def test_fig14_paper_calibration():
    # Fig. 14 (1500 rpm, 1000 N): striking velocity 0.6821 m/s, x_c,max = 7.173 um.
    # x_c,max is the calibration target of PAPER_KN_EDGE (tolerance: its 4-digit rounding);
    # v_0 follows from Eq. 9-14 with this model's F_co and is 7.4 % high (docs/validation.md).
    imp = _impact(radial_load=1000.0, **{"contact.calibration": "paper"})
    assert imp.x_cmax == pytest.approx(7.173e-6, rel=2e-4)
    assert imp.velocity == pytest.approx(0.6821, rel=0.10)
    assert PAPER_KN_EDGE > 0


def test_impact_grows_with_load_on_the_ball():
    low = _impact(**{"defect.angle_deg": 30.0})
    high = _impact(**{"defect.angle_deg": 1.9})  # Fig. 19: one ball carries the load
    assert high.contact_force > low.contact_force
    assert high.velocity > low.velocity and high.force > low.force


def test_defect_outside_load_zone_has_no_impact():
    imp = _impact(**{"defect.angle_deg": 180.0})
    assert imp.contact_force == 0.0


def test_compiled_strike_root_is_the_root_of_eq16():
    """The compiled Eq. 16 root (faults/impact._strike: Newton guarded by its bracket, to 4
    ulp) against scipy's brentq at rtol 1e-14, over loads of 0.5-1000 N, 3 rolling speeds
    and 3 defect sizes on either race: the same root within 1e-13, and no float next to it
    has a smaller residual."""
    from scipy.optimize import brentq

    from bearing_sim_ros.physics.faults.impact import impact
    from bearing_sim_ros.physics.geometry import INNER, OUTER, defect_geometry

    mb, edge = 2.05e-3, 3e10
    for kind in (OUTER, INNER):
        for length in (1.778e-4, 5.33e-4, 1e-3):
            g = defect_geometry(kind, 0.03904, 0.00794, length, 1e-5)
            for f in (0.5, 5.0, 50.0, 200.0, 1000.0):
                for v2 in (0.5, 1.5, 3.0):
                    imp = impact(f, mb, 0.00397, 0.0235, v2, 75.0, g, edge)
                    a = 10.0 * f * math.cos(g.eta) / (7.0 * mb)
                    b = 4.0 * edge / (7.0 * mb)

                    def res(x, v=imp.velocity, a=a, b=b):
                        return v * v + a * x - b * x ** 2.5
                    ref = brentq(res, 0.0, 2.0 * imp.x_cmax, xtol=1e-18, rtol=1e-14)
                    assert imp.x_cmax == pytest.approx(ref, rel=1e-13)
                    x = imp.x_cmax
                    for y in (np.nextafter(x, 0.0), np.nextafter(x, 1.0)):
                        assert abs(res(x)) <= abs(res(y)) * (1 + 1e-9) + 1e-30


def test_the_kinetic_reading_is_the_hertz_impact_of_the_striking_velocity():
    """contact.impact_load 'kinetic' (docs/model.md, the impact's static term): Eq. 16
    without its A x term, the Hertz impact of the striking velocity alone (Johnson 1985,
    Sec. 11.4): 7/10 m_b v_0^2 = 2/5 k_c x^2.5, so x_cmax = (7 m_b v_0^2 / (4 k_c))^(2/5) (to
    1e-13), F_imp = k_c x_cmax^1.5, the pulse 2 t_c with t_c = x_cmax / v_0 int_0^1 du /
    sqrt(1 - u^2.5) = 1.4716 x_cmax / v_0 (to 1e-6), so F grows as v_0^(6/5) while Eq. 16
    as printed stays above 2.5 F_co cos(eta) at any v_0. The kinematics (v_0, omega_f) are
    the same in both readings."""
    from scipy.integrate import quad

    from bearing_sim_ros.physics.faults.impact import impact
    from bearing_sim_ros.physics.geometry import defect_geometry

    mb, edge = 2.06e-3, 3e10
    shape = quad(lambda u: 1.0 / math.sqrt(1.0 - u ** 2.5), 0.0, 1.0)[0]
    assert shape == pytest.approx(1.4716, abs=1e-4)
    forces = {}
    for length in (1.778e-4, 3.556e-4, 5.334e-4):
        g = defect_geometry(OUTER, 0.03904, 0.00794, length, 1e-5)
        kin = impact(30.0, mb, 0.00397, 0.0235, 1.76, 75.0, g, edge, reading="kinetic")
        paper = impact(30.0, mb, 0.00397, 0.0235, 1.76, 75.0, g, edge)
        assert kin.velocity == paper.velocity and kin.omega_f == paper.omega_f
        x = (7.0 * mb * kin.velocity ** 2 / (4.0 * edge)) ** 0.4
        assert kin.x_cmax == pytest.approx(x, rel=1e-13)
        assert kin.force == pytest.approx(edge * x ** 1.5, rel=1e-13)
        assert kin.duration == pytest.approx(2.0 * shape * x / kin.velocity, rel=1e-6)
        assert paper.force > 2.5 * 30.0 * math.cos(g.eta) > kin.force
        forces[length] = (kin.velocity, kin.force)
    (v1, f1), (v3, f3) = forces[1.778e-4], forces[5.334e-4]
    assert f3 / f1 == pytest.approx((v3 / v1) ** 1.2, rel=1e-12)
    assert v3 / v1 > 2.5
    p = ModelParameters().with_updates({"contact.impact_load": "kinetic"})
    assert derive(p).faults[0].impact.force < derive(ModelParameters()).faults[0].impact.force


def test_the_static_reading_is_eq16_without_the_striking_velocity():
    """contact.impact_load 'static' (docs/model.md, the impact's static term): Eq. 16 with
    v_0 = 0, 0 = A x - B x^2.5, so F_imp = k_c (A / B) = 2.5 F_co cos(eta) (to 1e-12) for any
    defect size, in proportion to the ball's load and 0 without it; the pulse 2 t_c with
    t_c = int_0^x_cmax dx / sqrt(A x - B x^2.5), against scipy's quadrature (to 1e-9); and
    the printed Eq. 16's force above it (its striking velocity adds to the load)."""
    from scipy.integrate import quad

    from bearing_sim_ros.physics.faults.impact import STATIC_SHAPE, impact
    from bearing_sim_ros.physics.geometry import defect_geometry

    mb, edge = 2.06e-3, 3e10
    shape = quad(lambda s: 1.0 / math.sqrt(s - s ** 2.5), 0.0, 1.0, limit=200)[0]
    assert STATIC_SHAPE == pytest.approx(shape, rel=1e-9)
    for length in (1.778e-4, 5.334e-4):
        g = defect_geometry(OUTER, 0.03904, 0.00794, length, 1e-5)
        for f_co in (5.0, 30.0, 120.0):
            st = impact(f_co, mb, 0.00397, 0.0235, 1.76, 75.0, g, edge, reading="static")
            paper = impact(f_co, mb, 0.00397, 0.0235, 1.76, 75.0, g, edge, reading="paper")
            assert st.force == pytest.approx(2.5 * f_co * math.cos(g.eta), rel=1e-12)
            assert st.velocity == 0.0 and st.omega_f == paper.omega_f
            a = 10.0 * f_co * math.cos(g.eta) / (7.0 * mb)
            b = 4.0 * edge / (7.0 * mb)
            t_c = quad(lambda x: 1.0 / math.sqrt(a * x - b * x ** 2.5), 0.0, st.x_cmax,
                       limit=200)[0]
            assert st.duration == pytest.approx(2.0 * t_c, rel=1e-9)
            assert paper.force > st.force
        assert impact(0.0, mb, 0.00397, 0.0235, 1.76, 75.0, g, edge,
                      reading="static").force == 0.0
    p = ModelParameters().with_updates({"contact.impact_load": "static"})
    imp = derive(p).faults[0].impact
    assert imp.force == pytest.approx(2.5 * imp.contact_force
                                      * math.cos(derive(p).faults[0].geometry.eta), rel=1e-12)


def test_the_unloaded_reading_strikes_with_the_load_the_defect_took_off():
    """contact.impact_load 'unloaded' (docs/model.md, the impact's static term): the static
    reading on F_co - K_d (delta - h)_+^1.5, delta = (F_co / K_n)^(2/3), h the defect's depth
    at its centre (to 1e-12). A defect deeper than the ball's approach (0.021 in, h = 9 um)
    strikes with the whole load, as the static reading; a shallow one (0.007 in, h = 1 um)
    with a part that grows more slowly than the load: with K_d = K_n, as 1.5 K_n^(2/3)
    F_co^(1/3) h for delta >> h (the ratio of the reliefs at 2000 and 250 N, 8x the load, is
    8^(1/3) = 2 within 12 %, the next terms in h / delta). The kinematics and the whole load
    (omega_f, rf: the sink's profile) are the ball's, and no load gives no strike."""
    from bearing_sim_ros.physics.faults.impact import impact, relieved_load
    from bearing_sim_ros.physics.geometry import defect_geometry

    mb, edge, kn, kd = 2.06e-3, 3e10, 9.3e9, 6.65e9
    args = (mb, 0.00397, 0.0235, 1.76, 75.0)
    small = defect_geometry(OUTER, 0.03904, 0.00794, 1.778e-4, 0.0)
    wide = defect_geometry(OUTER, 0.03904, 0.00794, 5.334e-4, 0.0)
    assert small.max_sink == pytest.approx(1.0e-6, rel=0.01)
    assert wide.max_sink == pytest.approx(8.97e-6, rel=0.01)
    for f_co in (5.0, 30.0, 120.0):
        st = impact(f_co, *args, wide, edge, reading="static")
        un = impact(f_co, *args, wide, edge, reading="unloaded", stiffness=(kn, kd))
        assert un.force == pytest.approx(st.force, rel=1e-12)  # (F / K_n)^(2/3) < 9 um
        delta = (f_co / kn) ** (2.0 / 3.0)
        lost = f_co - kd * max(delta - small.max_sink, 0.0) ** 1.5
        un = impact(f_co, *args, small, edge, reading="unloaded", stiffness=(kn, kd))
        st = impact(lost, *args, small, edge, reading="static")
        assert relieved_load(f_co, kn, kd, small.max_sink) == pytest.approx(lost, rel=1e-12)
        assert un.force == pytest.approx(2.5 * lost * math.cos(small.eta), rel=1e-12)
        assert un.duration == st.duration and un.x_cmax == st.x_cmax
        whole = impact(f_co, *args, small, edge, reading="static")
        assert un.contact_force == f_co and un.rf == whole.rf and un.omega_f == whole.omega_f
        assert un.velocity == 0.0 and 0.0 < un.force <= whole.force
        assert (un.force < whole.force) == (delta > small.max_sink)  # 5 N: 0.66 um, all
    assert impact(0.0, *args, small, edge, reading="unloaded", stiffness=(kn, kd)).force == 0.0
    ratio = relieved_load(2000.0, kn, kn, small.max_sink) / relieved_load(250.0, kn, kn,
                                                                          small.max_sink)
    assert ratio == pytest.approx(2.0, rel=0.12)
    with pytest.raises(ValueError, match="stiffness"):
        impact(30.0, *args, small, edge, reading="unloaded")
    p = ModelParameters().with_updates({"contact.impact_load": "unloaded"})
    d = derive(p)
    imp = d.faults[0].impact
    lost = relieved_load(imp.contact_force, d.kn, d.kn_defect, d.faults[0].geometry.max_sink)
    assert imp.force == pytest.approx(2.5 * lost * math.cos(d.faults[0].geometry.eta),
                                      rel=1e-12)


def test_the_moving_defects_strike_with_their_own_relieved_load():
    """The 'unloaded' reading on the inner race (its K_d: its own edge in series with the
    outer race) and a ball's defect (the race's K_n on both sides): each meeting's force is
    2.5 cos(eta) times relieved_load with the fault's own constants and depth (to 1e-12)."""
    from bearing_sim_ros.physics.faults.impact import relieved_load

    for group in ("inner_defect", "ball_defect"):
        p = ModelParameters().with_updates({"defect.enabled": False, f"{group}.enabled": True,
                                            "contact.impact_load": "unloaded"})
        d = derive(p)
        fault = d.faults[0]
        kn, kd = fault.stiffness
        assert kn == d.kn
        for j in (0, 1):
            g = fault.geometry if group == "inner_defect" else fault.geometries[j % 2]
            imp = fault.meeting(j, 60.0, 100.0)
            lost = relieved_load(60.0, kn, kd, g.max_sink)
            assert 0.0 < lost <= 60.0
            assert imp.force == pytest.approx(2.5 * lost * math.cos(g.eta), rel=1e-12)
