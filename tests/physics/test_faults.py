"""The fault types beyond the paper's outer race and the imperfections of a real machine
(issue 13): inner race, rolling element, several defects, slip, shaft forcing, ramps and
growth. Each test states the figure it checks and its tolerance."""

import math

import numpy as np
import pytest

from bearing_sim_ros.monitor.analysis import (
    amplitude_spectrum,
    envelope,
    line_amplitude,
    spectral_kurtosis_band,
)
from bearing_sim_ros.physics.derived import derive
from bearing_sim_ros.physics.kinematics import kinematics
from bearing_sim_ros.physics.modes import housing_response
from bearing_sim_ros.physics.parameters import ModelParameters
from bearing_sim_ros.physics.schedule import CageSchedule, SlipClock
from bearing_sim_ros.physics.simulator import Simulator

HEALTHY = ModelParameters().with_updates({"defect.enabled": False})
#: the CWRU drive-end bearing, SKF 6205 (../shared/data/cwru/README)
CWRU = HEALTHY.with_updates({"bearing.n_balls": 9, "bearing.ball_diameter": 7.94e-3,
                             "bearing.pitch_diameter": 39.04e-3, "speed_rpm": 1797.0,
                             "radial_load": 200.0})
INNER = {"inner_defect.enabled": True}
BALL = {"ball_defect.enabled": True}
CASES = {"inner": INNER, "ball": BALL,
         "outer+inner": {"defect.enabled": True, **INNER},
         "two outer": {"defect.enabled": True, "defect.count": 2, "defect.spacing_deg": 20.0},
         "slip": {"defect.enabled": True, "slip.std": 0.02, "slip.correlation_time": 0.01},
         "unbalance": {"forcing.unbalance": 1e-3, "forcing.misalignment": 1e-4, **INNER},
         "ramp": {**INNER, "ramp.speed_rate": 20000.0, "ramp.load_rate": 5000.0,
                  "ramp.interval": 0.004},
         "growth": {**BALL, "defect.enabled": True, "growth.law": "linear",
                    "growth.rate": 5e-3, "growth.interval": 0.01},
         "rough ball": {**BALL, "ball_defect.axis_sweep": 0.01, "ball_defect.roughness": 0.05,
                        "ball_defect.seed": 3},
         "real machine": {"defect.enabled": True, **INNER, **BALL,
                          "bearing.clearance": -10e-6, "structure.cross_axis": 0.5,
                          "forcing.unbalance": 2e-3, "forcing.bearing_share": 0.5,
                          "bearing.ball_size_spread": 1e-6, "ball_defect.roughness": 0.01}}


def _run(params, durations, method="linear_map", update=None):
    sim = Simulator(params, method=method)
    chunks = []
    for i, d in enumerate(durations):
        if update is not None and i == 1:
            sim.update(update)
        chunks.append(sim.advance(d))
    from bearing_sim_ros.physics.output import Chunk
    return Chunk.concatenate(chunks), sim


def _update(name):
    # the rough ball: a change mid-run rebuilds the fault, its sweeps and noise run on
    return ({"speed_rpm": 1900.0, "radial_load": 300.0} if name in ("ramp", "rough ball")
            else None)


@pytest.mark.parametrize("name", sorted(CASES))
def test_chunking_gives_identical_samples(name):
    """Any split of a run gives the same samples bit for bit (the same impacts too), with
    every new fault and imperfection on; the ramp case changes speed and load mid-run."""
    p = HEALTHY.with_updates(CASES[name])
    whole, _ = _run(p, [0.013, 0.067], update=_update(name))
    parts, _ = _run(p, [0.013, 0.0071, 0.0299, 0.011, 0.019], update=_update(name))
    assert np.array_equal(whole.housing_accel, parts.housing_accel)
    assert np.array_equal(whole.shaft_accel, parts.shaft_accel)
    assert np.array_equal(whole.n_lz, parts.n_lz)
    assert np.array_equal(whole.impacts.t, parts.impacts.t)
    assert np.all(np.isfinite(whole.housing_accel))


@pytest.mark.parametrize("name", ["inner", "ball", "unbalance", "real machine"])
def test_fast_path_matches_explicit_and_direct(name):
    """The map path and the explicit RK4 on the tables (the phase table, and each window's
    table of 512 points) agree with Eq. 22 solved at every stage to 1e-3 relative RMS of the
    housing acceleration: inside the convergence figures of docs/validation.md (the outer
    race's own table: 2-4e-3, the tolerance where the outer race is on too)."""
    p = HEALTHY.with_updates(CASES[name])
    tol = 4e-3 if p.defect.enabled else 1e-3
    ref, _ = _run(p, [0.04], method="direct")
    for method in ("linear_map", "explicit"):
        got, _ = _run(p, [0.04], method=method)
        d = got.housing_accel - ref.housing_accel
        err = np.sqrt(np.mean(d * d) / np.mean(ref.housing_accel ** 2))
        assert err <= tol, (method, err)


def test_cwru_6205_fault_frequencies():
    """CWRU's published defect frequencies (multiples of the shaft speed) for the 6205:
    BPFI 5.4152, BPFO 3.5848, FTF 0.39828, 2 x BSF 4.7135 (to 1e-4)."""
    k = kinematics(60.0, 39.04e-3, 7.94e-3, 9)
    assert k.bpfi == pytest.approx(5.4152, abs=1e-4)
    assert k.bpfo == pytest.approx(3.5848, abs=1e-4)
    assert k.ftf == pytest.approx(0.39828, abs=1e-4)
    assert 2 * k.bsf == pytest.approx(4.7135, abs=1e-4)


def _envelope_spectrum(x, rate, f_min):
    band = spectral_kurtosis_band(x, rate, f_min)
    return amplitude_spectrum(envelope(x, rate, band), rate)


def _fault_envelope(base, fault, duration):
    """(f, envelope spectrum, kinematics, bin width) of the housing acceleration at 50 kHz."""
    p = (HEALTHY if base == "paper" else CWRU).with_updates(fault)
    chunk, sim = _run(p, [duration])
    rate = 1.0 / (p.dt * 40)
    f, a = _envelope_spectrum(chunk.housing_accel[::40], rate, 2000.0)
    return f, a, sim.derived.kin, f[1] - f[0]


def _line(f, a, f0, width):
    sel = np.abs(f - f0) <= width
    return float(a[sel].max())


def _floor(f, a, lo, hi):
    sel = (f >= lo) & (f <= hi)
    return float(np.median(a[sel]))


@pytest.mark.parametrize("base", ["paper", "cwru"])
def test_inner_race_envelope_bpfi_with_shaft_sidebands(base):
    """An inner-race defect: the envelope spectrum's line at BPFI (within one bin of the
    kinematic value) and sidebands at BPFI +- f_s, each at least 5x the median floor of
    the envelope spectrum (McFadden & Smith 1984)."""
    f, a, kin, df = _fault_envelope(base, INNER, 1.0)
    floor = _floor(f, a, 5.0, 6 * kin.bpfi)
    peak = _line(f, a, kin.bpfi, 1.01 * df)
    assert f[np.argmax(np.where(np.abs(f - kin.bpfi) < 0.1 * kin.bpfi, a, 0))] == \
        pytest.approx(kin.bpfi, abs=1.01 * df)
    assert peak >= 5 * floor
    for side in (kin.bpfi - kin.shaft_hz, kin.bpfi + kin.shaft_hz):
        assert _line(f, a, side, 1.01 * df) >= 5 * floor, side


@pytest.mark.parametrize("base", ["paper", "cwru"])
def test_ball_defect_envelope_two_bsf_with_cage_sidebands(base):
    """A ball defect: the envelope spectrum's line at 2 x BSF with sidebands at 2 BSF +- FTF
    and the cage line FTF itself, each at least 5x the median floor (Randall & Antoni 2011)."""
    f, a, kin, df = _fault_envelope(base, BALL, 1.5)
    floor = _floor(f, a, 5.0, 6 * kin.bsf)
    for f0 in (2 * kin.bsf, 2 * kin.bsf - kin.ftf, 2 * kin.bsf + kin.ftf, kin.ftf):
        assert _line(f, a, f0, 1.01 * df) >= 5 * floor, f0


def test_inner_race_impacts_follow_the_load_zone():
    """The inner-race defect meets a ball at BPFI (impact spacing 1/BPFI to 1e-9 s on a
    steady run) and strikes only inside the load zone (|ball angle| < 90 deg), harder near
    the load line: the load-zone modulation."""
    p = HEALTHY.with_updates(INNER)
    chunk, sim = _run(p, [0.4])
    ev = chunk.impacts
    assert len(ev) > 10
    kin = sim.derived.kin
    gaps = np.diff(ev.t) * kin.bpfi
    assert np.allclose(gaps, np.round(gaps), atol=1e-6)
    psi = sim.schedule.angles_at(ev.t / p.dt)
    ang = np.remainder(psi + (ev.ball - 1) * sim.derived.spacing + np.pi, 2 * np.pi) - np.pi
    assert np.all(np.abs(ang) < np.pi / 2)
    near, far = ev.force[np.abs(ang) < 0.2], ev.force[np.abs(ang) > 0.45]
    assert near.size and far.size and near.mean() > far.mean()


def test_inner_race_sink_includes_convex_curvature():
    """The inner race's deepest sink is (R_b + r_d)(1 - cos eta) + (R_i - r_d)(1 - cos
    theta_d/2) (physics/geometry.py), deeper than the outer race's Eq. 23 for the same
    defect; the ball's defect sinks the races by ~ a^2/8 (1/R_b -+ 1/R_race)."""
    from bearing_sim_ros.physics.geometry import (
        BALL_INNER,
        BALL_OUTER,
        INNER,
        OUTER,
        defect_geometry,
    )
    args = (32.94e-3, 8.7e-3, 1e-3, 1e-5)
    rb, ri, ro, r = 4.35e-3, (32.94e-3 - 8.7e-3) / 2, (32.94e-3 + 8.7e-3) / 2, 1e-5
    gi, go = defect_geometry(INNER, *args), defect_geometry(OUTER, *args)
    half = 0.5e-3 + r
    expect = (rb + r) * (1 - math.cos(math.asin(half / (rb + r)))) + (ri - r) * (
        1 - math.cos(math.asin(half / (ri - r))))
    assert gi.max_sink == pytest.approx(expect, rel=1e-12)
    assert gi.max_sink > go.max_sink
    a = 1e-3
    for kind, sign, race in ((BALL_INNER, 1, ri), (BALL_OUTER, -1, ro)):
        g = defect_geometry(kind, *args)
        assert g.max_sink == pytest.approx(a * a / 8 * (1 / rb + sign / race), rel=0.05)


def test_slip_spreads_impact_intervals_to_the_configured_value():
    """With slip.std = 2 % the spread (std / mean) of the intervals between balls passing a
    fixed place is 2 % within 10 % (100 s of the schedule, 1000 slip knots); without slip it
    is 0 (to 1e-12). The slip clock is the same whatever range is asked."""
    p = HEALTHY
    kin = kinematics(p.speed_rpm, p.bearing.pitch_diameter, p.bearing.ball_diameter, 7)
    dt = 5e-7
    clock = SlipClock(3, int(round(0.1 / dt)))
    sch = CageSchedule(dt, 0, 0.0, kin.cage_speed, 0.0, 2 * math.pi * kin.shaft_hz,
                       slip=0.02, clock=clock)
    n = int(100.0 / dt)
    _, t = sch.crossings(0.5, 2 * math.pi / 7, 0, n)
    gaps = np.diff(t)
    assert gaps.std() / gaps.mean() == pytest.approx(0.02, rel=0.10)
    assert gaps.mean() * kin.bpfo == pytest.approx(1.0, abs=0.005)
    _, t2 = sch.crossings(0.5, 2 * math.pi / 7, n // 3, n // 3 + 4_000_000)
    assert np.all(np.isin(t2, t))
    steady = CageSchedule(dt, 0, 0.0, kin.cage_speed)
    _, t3 = steady.crossings(0.5, 2 * math.pi / 7, 0, n // 10)
    assert np.diff(t3).std() / np.diff(t3).mean() < 1e-12


@pytest.mark.parametrize("cage, shaft", [(1.0, 0.0), (-1.0, 1.0), (2.7, 0.0)])
def test_crossings_with_slip_and_a_ramp_are_the_roots(cage, shaft):
    """The compiled crossings of L = cage psi + shaft theta (slip knots and a speed ramp:
    L quadratic in time between knots) are the roots: at each returned (j, t) L equals
    angle + j spacing to 1e-9 rad, every j between L(n_a) and L(n_b) is there once, in
    order, and a sub-range gives the same times."""
    dt = 5e-7
    sch = CageSchedule(dt, 1000, 0.3, 90.0, 0.1, 190.0, alpha_c=8.0, alpha_s=17.0, slip=0.02,
                       clock=SlipClock(5, 20_000))
    n_a, n_b, angle, spacing = 50_000, 2_050_000, 0.4, 2 * math.pi / 9
    js, t = sch.crossings(angle, spacing, n_a, n_b, cage, shaft)

    def big_l(s):
        return cage * sch.angles_at(s) + shaft * sch.shaft_angles_at(s)

    assert np.max(np.abs(big_l(t / dt) - (angle + js * spacing))) < 1e-9
    la, lb = big_l(np.array([float(n_a), float(n_b)]))
    expected = np.arange(math.ceil((la - angle) / spacing), math.floor((lb - angle) / spacing) + 1)
    assert np.array_equal(js, expected) and np.all(np.diff(t) > 0)
    j2, t2 = sch.crossings(angle, spacing, n_a + 300_001, n_b - 200_000, cage, shaft)
    assert np.array_equal(t2, t[np.isin(js, j2)])


def test_slip_in_the_simulator_moves_the_impacts():
    """The simulator's impacts with slip are the schedule's crossings (the same times), and
    differ from the pure-rolling ones; the output's cage angle is the slipping one."""
    p = HEALTHY.with_updates({"defect.enabled": True, "slip.std": 0.02,
                              "slip.correlation_time": 0.01})
    chunk, sim = _run(p, [0.3])
    ref, _ = _run(HEALTHY.with_updates({"defect.enabled": True}), [0.3])
    assert len(chunk.impacts) == len(ref.impacts)
    assert np.max(np.abs(chunk.impacts.t - ref.impacts.t)) > 1e-5
    assert np.allclose(chunk.cage_angle, sim.schedule.angles_at(
        np.arange(len(chunk), dtype=float)), rtol=0, atol=1e-12)


@pytest.mark.parametrize("formulation", ["rig", "grounded"])
def test_unbalance_line_follows_the_structure_response(formulation):
    """The 1X line of the housing acceleration equals m_u e omega_s^2 |H_h(omega_s)| within
    3 %, H the structure's frequency response with the mean ball stiffness and damping (the
    stiffness varies with the cage phase, which the mean does not carry: measured 0.01 % in
    the rig, 2 % on the grounded housing); the 2X line k_c delta |H_h(2 omega_s)| likewise.
    The forced response is read as the difference from
    the same run unforced (the equations are linear in the forcing for a given cage phase,
    so this removes the varying-compliance lines, whose leakage reaches the 1X line of the
    stiff grounded housing)."""
    p = HEALTHY.with_updates({"formulation": formulation, "forcing.unbalance": 2e-3,
                              "forcing.misalignment": 2e-4, "forcing.coupling_stiffness": 1e6,
                              "forcing.unbalance_phase_deg": 40.0})
    chunk, sim = _run(p, [0.04, 0.8])  # the first chunk lets the transient ring down
    free, _ = _run(HEALTHY.with_updates({"formulation": formulation}), [0.04, 0.8])
    x = (chunk.housing_accel - free.housing_accel)[int(0.04 / p.dt)::10]
    rate = 1 / (10 * p.dt)
    fs = p.speed_rpm / 60
    f1 = 2e-3 * (2 * math.pi * fs) ** 2
    got1 = line_amplitude(x, rate, fs)
    got2 = line_amplitude(x, rate, 2 * fs)
    assert got1 == pytest.approx(f1 * housing_response(sim.derived, fs), rel=0.03)
    assert got2 == pytest.approx(1e6 * 2e-4 * housing_response(sim.derived, 2 * fs), rel=0.03)


def test_speed_ramp_phase_is_continuous_and_reaches_the_target():
    """A speed command ramps at ramp.speed_rate: after (target - start) / rate the speed in
    force is the target; the shaft speed between stairs changes linearly (the cage angle's
    second difference is the ramp's acceleration to 1e-6 of it); no state jump."""
    p = HEALTHY.with_updates({"ramp.speed_rate": 3000.0, "ramp.interval": 0.01})
    sim = Simulator(p)
    sim.advance(0.02)
    sim.update({"speed_rpm": 1800.0})
    c = sim.advance(0.05)
    assert sim.current_params.speed_rpm == pytest.approx(1650.0, abs=1e-9) or \
        1500.0 < sim.current_params.speed_rpm < 1800.0
    ang = c.cage_angle
    acc = np.diff(ang, 2)[:1000].mean() / p.dt ** 2
    g = p.bearing.ball_diameter / p.bearing.pitch_diameter
    expect = 2 * math.pi * 3000.0 / 60 * (1 - g) / 2
    assert acc == pytest.approx(expect, rel=1e-6)
    sim.advance(0.06)
    assert sim.current_params.speed_rpm == 1800.0
    assert sim.params.speed_rpm == 1800.0


def test_load_ramp_on_stairs():
    """A load command ramps at ramp.load_rate on stairs of ramp.interval, each at the value
    of its middle; the target is reached after (target - start) / rate."""
    p = HEALTHY.with_updates({"ramp.load_rate": 1000.0, "ramp.interval": 0.01})
    sim = Simulator(p)
    sim.update({"radial_load": 200.0})
    loads = []
    for _ in range(12):
        sim.advance(0.01)
        loads.append(sim.current_params.radial_load)
    assert loads[0] == pytest.approx(115.0, abs=1e-9)   # stair [10 ms, 20 ms)
    assert np.all(np.diff(loads) >= 0)
    assert loads[-1] == 200.0


def test_defect_growth_linear_law_and_cap():
    """growth.law linear: the defect length in force is L0 + rate t on stairs of
    growth.interval (to 1e-12), capped at growth.max_length; the impact grows with it."""
    p = HEALTHY.with_updates({"defect.enabled": True, "growth.law": "linear",
                              "growth.rate": 2e-3, "growth.interval": 0.05,
                              "growth.max_length": 1.15e-3})
    sim = Simulator(p)
    sim.advance(0.05)
    assert sim.current_params.defect.length == pytest.approx(1.1e-3, rel=1e-12)
    sim.advance(0.05)
    assert sim.current_params.defect.length == pytest.approx(1.15e-3, rel=1e-12)
    sim.advance(0.05)
    assert sim.current_params.defect.length == pytest.approx(1.15e-3, rel=1e-12)
    assert sim.params.defect.length == 1e-3
    assert derive(sim.current_params).outer_race.impact.force != \
        derive(p).outer_race.impact.force


def test_exponential_growth():
    """growth.law exponential: L0 exp(t / tau) at the stair times (to 1e-12)."""
    p = HEALTHY.with_updates({"defect.enabled": True, "growth.law": "exponential",
                              "growth.time_constant": 1.0, "growth.interval": 0.02})
    sim = Simulator(p)
    sim.advance(0.04)
    assert sim.current_params.defect.length == pytest.approx(1e-3 * math.exp(0.04), rel=1e-12)


def test_bad_fault_parameters_name_the_field():
    """A defect on a ball that does not exist, a defect larger than the ball, overlapping
    defects, a spin axis swept faster than 0.01 s: each refused with the field named."""
    from bearing_sim_ros.errors import ParameterError
    for upd, field in (({"ball_defect.enabled": True, "ball_defect.ball": 8}, "ball_defect.ball"),
                       ({"inner_defect.enabled": True, "inner_defect.length": 9e-3},
                        "inner_defect.length"),
                       ({"defect.count": 2, "defect.spacing_deg": 0.5}, "defect.spacing_deg"),
                       ({"ball_defect.axis_sweep": 1e-4}, "ball_defect.axis_sweep")):
        with pytest.raises(ParameterError, match=field.replace(".", r"\.")):
            HEALTHY.with_updates({"defect.enabled": True, **upd})


def test_ball_size_spread_gives_each_ball_its_own_impact():
    """bearing.ball_size_spread: each ball (0.5 um deviations, seeded) carries its own load at
    the defect, so the impact force depends on the ball number (one pattern per cage
    revolution: FTF) and is the same for the same ball every pass; larger balls strike
    harder (correlation > 0.6: the neighbours' sizes share in each ball's load); 0 (the
    default) gives every ball the same impact."""
    from bearing_sim_ros.physics.derived import ball_deviations

    p = HEALTHY.with_updates({"defect.enabled": True, "defect.angle_deg": 0.0,
                              "bearing.ball_size_spread": 0.5e-6, "bearing.ball_size_seed": 4})
    chunk, sim = _run(p, [0.5])
    ev = chunk.impacts
    by_ball = {b: ev.force[ev.ball == b] for b in np.unique(ev.ball)}
    assert len(by_ball) == 7 and all(np.ptp(f) == 0.0 for f in by_ball.values())
    means = np.array([by_ball[b][0] for b in sorted(by_ball)])
    assert np.ptp(means) / means.mean() > 0.02
    deltas = ball_deviations(p)
    assert np.corrcoef(deltas, means)[0, 1] > 0.6
    plain, _ = _run(HEALTHY.with_updates({"defect.enabled": True, "defect.angle_deg": 0.0}),
                    [0.5])
    assert np.ptp(plain.impacts.force) == 0.0


def test_two_outer_race_spalls_both_strike():
    """defect.count = 2, 15 deg apart, both inside the load zone: every ball strikes each
    spall, so there are twice the impacts of one spall (to one impact at the run's ends),
    at the two centres' crossing times."""
    one = HEALTHY.with_updates({"defect.enabled": True, "defect.angle_deg": -7.5})
    two = one.with_updates({"defect.count": 2, "defect.spacing_deg": 15.0})
    a, _ = _run(one, [0.3])
    b, sim = _run(two, [0.3])
    assert len(a.impacts) > 10
    assert abs(len(b.impacts) - 2 * len(a.impacts)) <= 1
    centres = sim.derived.outer_race.centers
    psi = sim.schedule.angles_at(b.impacts.t / two.dt)
    ang = np.remainder(psi + (b.impacts.ball - 1) * sim.derived.spacing + np.pi,
                       2 * np.pi) - np.pi
    assert np.all(np.min(np.abs(ang[:, None] - np.array(centres)[None, :]), axis=1) < 1e-6)


def _quasi_static_balls(params, psi=0.0):
    """(ball loads, cos psi_i) of Eq. 22 at cage angle psi."""
    from bearing_sim_ros.physics.kernels.quasi_static import ball_loads

    d = derive(params)
    n = d.bearing.n_balls
    forces = np.zeros(n)
    ball_loads(psi, d.bearing, np.empty(n), np.empty(n), np.empty(n), forces)
    return forces, np.cos(psi + np.arange(n) * d.bearing.spacing)


def test_negative_clearance_preloads_the_balls_and_widens_the_load_zone():
    """An operating clearance below zero (a fit's interference; Oswald, Zaretsky & Poplawski,
    NASA/TM-2012-217115) preloads the balls: Eq. 22 still balances F_r (to 1e-9 relative),
    balls beyond 90 deg carry load, and the load zone grows from 3 to 9 balls of the 6205
    at 200 N (10 um to -20 um)."""
    counts = {}
    for c in (10e-6, -20e-6):
        q, cos = _quasi_static_balls(CWRU.with_updates({"bearing.clearance": c}))
        assert float(np.sum(q * cos)) == pytest.approx(200.0, rel=1e-9)
        counts[c] = int(np.sum(q > 0))
        if c < 0:
            assert np.all(q[cos < 0] > 0)
    assert counts == {10e-6: 3, -20e-6: 9}, counts


def test_impacts_meet_the_shaft_forcing_they_share():
    """forcing.bearing_share s: an outer-race impact meets the resultant of F_r (load line)
    and s m_u e omega^2 e^(i theta), both of its components: the load |F_r + s F_u e^(i theta)|
    about the resultant's line, turned by its angle from the load line. Each impact's force
    equals the one the same defect, turned back by that angle, gives at that static load (to
    1e-3: the film of Eq. 33 stays at F_r's, up to 1.2e-4 apart here), spanning about F_r -+
    s F_u; s = 0 leaves every impact alike (as before)."""
    u, share = 2e-3, 0.5
    p = CWRU.with_updates({"defect.enabled": True, "defect.length": 0.1778e-3,
                           "defect.depth": 0.2794e-3, "forcing.unbalance": u,
                           "forcing.bearing_share": share})
    chunk, sim = _run(p, [0.3])
    ev = chunk.impacts
    assert len(ev) >= 25
    kin = sim.derived.kin
    fu = u * (2 * np.pi * kin.shaft_hz) ** 2
    theta = sim.schedule.shaft_angles_at(ev.t / p.dt)
    turned = 0
    for t, th, force in list(zip(ev.t, theta, ev.force))[::5]:
        total = 200.0 + share * fu * np.exp(1j * th)
        turn = math.degrees(np.angle(total))
        turned += abs(turn) > 5.0
        static = derive(p.with_updates({"radial_load": float(abs(total)),
                                        "defect.angle_deg": p.defect.angle_deg - turn,
                                        "forcing.bearing_share": 0.0}))
        assert force == pytest.approx(static.faults[0].impact.force, rel=1e-3), t
    assert turned >= 2  # the transverse part counted
    assert ev.force.max() - ev.force.min() > 0.2 * ev.force.mean()
    flat, _ = _run(p.with_updates({"forcing.bearing_share": 0.0}), [0.3])
    assert np.ptp(flat.impacts.force) == 0.0


def test_a_static_side_load_turns_the_load_zone_towards_the_defect():
    """forcing.side_load S (N, across the load line, + toward 90 deg): a defect's impacts
    meet the resultant F_r + i S (faults/base.Strike.resultant), with no shaft forcing
    too: each impact of a defect at 3:00 (90 deg) equals the static one of the same defect
    turned back by arg(F_r + i S), at the load |F_r + i S|, to 1e-3 (the film stays at F_r's,
    as above); with S = F_r the ball at 3:00 is loaded as one 45 deg from the load line is
    without it, so the impacts are stronger than with S = 0; a negative S turns the zone
    away (weaker, or none: 135 deg from the resultant); S = 0 leaves the strike constant
    (Strike.varies false)."""
    from bearing_sim_ros.physics.faults.base import Strike

    assert not Strike(200.0).varies and Strike(200.0, side=10.0).varies
    base = CWRU.with_updates({"defect.enabled": True, "defect.length": 0.1778e-3,
                              "defect.depth": 0.2794e-3, "defect.angle_deg": 90.0,
                              "bearing.clearance": -5e-6})
    forces = {}
    for side in (-200.0, 0.0, 200.0):
        p = base.with_updates({"forcing.side_load": side})
        chunk, _ = _run(p, [0.1])
        ev = chunk.impacts
        assert len(ev) >= (10 if side >= 0.0 else 0)
        forces[side] = float(np.median(ev.force)) if len(ev) else 0.0
        if side and len(ev):
            turn = math.degrees(math.atan2(side, 200.0))
            static = derive(p.with_updates({"radial_load": math.hypot(200.0, side),
                                            "defect.angle_deg": 90.0 - turn,
                                            "forcing.side_load": 0.0}))
            assert ev.force == pytest.approx(static.faults[0].impact.force, rel=1e-3)
        elif side == 0.0:
            assert np.ptp(ev.force) == 0.0
    assert forces[200.0] > 1.2 * forces[0.0] > 1.44 * forces[-200.0]


def test_a_defect_opposite_the_load_zone_meets_a_rotating_load_once_per_revolution():
    """The resultant's direction (faults/base.Strike.at): with s F_u above F_r the load zone
    turns all the way round once per revolution, so a defect at 12:00 (180 deg), where the
    static load leaves the ball unloaded, is struck by the balls that pass it while the load
    points at it and by none of the others; in the 1-D reading (the load-line part alone) it
    would be struck by none. Checked against Eq. 22 about the resultant: a ball's load at
    the defect is the healthy distribution's at 180 deg - arg(F) under |F|."""
    from bearing_sim_ros.physics.faults.base import Strike

    strike = Strike(50.0, 1.0, 30.0 + 40.0j)

    class Clock:
        dt = 1.0

        def shaft_angles_at(self, n):
            return np.asarray(n, dtype=float)

    load, turn = strike.at(Clock(), np.array([0.0, math.pi / 2, math.pi]))
    want = [50 + 30 + 40j, 50 + 1j * (30 + 40j), 50 - (30 + 40j)]
    assert load == pytest.approx(np.abs(want), rel=1e-12)
    assert turn == pytest.approx(np.angle(want), rel=1e-12)
    u = 3e-3
    p = CWRU.with_updates({"defect.enabled": True, "defect.length": 0.5334e-3,
                           "defect.depth": 0.2794e-3, "defect.angle_deg": 180.0,
                           "radial_load": 50.0, "forcing.unbalance": u,
                           "forcing.bearing_share": 1.0})
    sim = Simulator(p)
    fault = sim.derived.faults[0]
    revs = 10
    n = int(revs / sim.derived.kin.shaft_hz / p.dt)
    events, _, _ = fault.events(sim.schedule, 0, n)
    passed = revs * sim.derived.kin.bpfo / sim.derived.kin.shaft_hz  # balls at the defect
    assert 3 <= len(events.t) <= passed / 2
    theta = sim.schedule.shaft_angles_at(events.t / p.dt)
    fu = u * (2 * np.pi * sim.derived.kin.shaft_hz) ** 2
    total = 50.0 + fu * np.exp(1j * theta)
    assert np.all(np.cos(np.angle(total) - math.pi) > 0.5)  # the load towards the defect
    for t, f, ball in zip(events.t, events.force, events.ball):
        lt = 50.0 + fu * np.exp(1j * sim.schedule.shaft_angles_at(np.array([t / p.dt]))[0])
        entry = math.pi - fault.geometry.theta_d / 2.0
        f_co = sim.derived.faults[0]._ball_force(entry - float(np.angle(lt)), int(ball) - 1,
                                                 float(abs(lt)))
        assert f == pytest.approx(fault._impact_at(f_co).force, rel=1e-12)
    static = derive(p.with_updates({"forcing.bearing_share": 0.0}))
    assert static.faults[0].impact.contact_force == 0.0  # unloaded at 12:00 without it
    quiet = derive(p.with_updates({"forcing.unbalance": 0.0}))
    assert quiet.faults[0].events(Simulator(p.with_updates({"forcing.unbalance": 0.0})
                                            ).schedule, 0, n)[0].t.size == 0


def test_cross_axis_transmission_of_impacts_across_the_load_line():
    """structure.cross_axis kappa: an impact along angle phi from the load line pushes the
    housing with sqrt(cos^2 + kappa^2 sin^2) of its force, the sign of cos (0: cos, the
    1-D model); checked on every inner-race impact's pulse (to 1e-12)."""
    from bearing_sim_ros.physics.faults.base import Strike

    assert Strike(100.0).project(0.3) == math.cos(0.3)
    assert Strike(100.0, cross_axis=0.5).project(math.pi / 2) == pytest.approx(0.5)
    assert Strike(100.0, cross_axis=0.5).project(math.pi) == pytest.approx(-1.0)
    for kappa in (0.0, 0.6):
        p = HEALTHY.with_updates({**INNER, "bearing.clearance": -20e-6,
                                  "structure.cross_axis": kappa})
        sim = Simulator(p)
        fault = sim.derived.faults[0]
        events, pulses, _ = fault.events(sim.schedule, 0, int(0.2 / p.dt))
        psi = sim.schedule.angles_at(events.t / p.dt)
        ang = psi + (events.ball - 1) * sim.derived.spacing - fault.geometry.eta
        c, s = np.cos(ang), np.sin(ang)
        want = np.sign(c) * np.sqrt(c * c + kappa * kappa * s * s)
        assert np.allclose(pulses.peak / events.force, want, rtol=0, atol=1e-12)
        assert np.any(np.abs(c) < 0.3)


def test_tables_filled_in_parallel_equal_one_run():
    """The phase table and the step maps filled in parallel row ranges (kernels/blocks.py)
    equal the same builders run over all rows in one call, bit for bit: every block's
    Newton run restarts at its first row wherever the ranges are cut."""
    from bearing_sim_ros.physics.kernels.blocks import fill_rows
    from bearing_sim_ros.physics.kernels.linear_map import build_map
    from bearing_sim_ros.physics.kernels.quasi_static import TABLE_BLOCK, build_table

    sim = Simulator(HEALTHY.with_updates({"defect.enabled": True}))
    d, tab = sim.derived, sim.tables
    n_grid = tab.n_grid
    one = np.empty((n_grid + 1, 4))
    build_table(d.bearing, d.dynamics, n_grid, one, 0, n_grid + 1)
    assert np.array_equal(one, tab.table)
    split = np.empty_like(one)
    fill_rows(build_table, n_grid + 1, TABLE_BLOCK, d.bearing, d.dynamics, n_grid, split)
    assert np.array_equal(split, one)
    maps = tab._replace(maps=np.empty_like(tab.maps))
    build_map(d.dynamics, maps, d.kin.cage_speed * HEALTHY.dt, HEALTHY.dt, 0, tab.n_map + 1)
    assert np.array_equal(maps.maps, tab.maps)


@pytest.mark.parametrize("name", ["growth", "ramp", "two outer", "unbalance"])
def test_tables_filled_in_the_background_are_read_only_where_filled(name, monkeypatch):
    """After a change the fast path's tables are filled in background threads from the
    cage phase of now (physics/simulator.py, kernels/blocks.BlockFill) and a step waits for
    the rows it reads. With every block delayed 3 ms and the rows NaN until filled (a block
    not waited for is still NaN when read, and makes the step non-finite), the run has no
    non-finite step and equals the same run with every table complete before its first
    step, bit for bit; with speed ramps, defect growth (a new table at every stair), two
    defects and a shaft force."""
    import time

    from bearing_sim_ros.physics import simulator
    from bearing_sim_ros.physics.kernels import blocks

    p = HEALTHY.with_updates(CASES[name])
    with monkeypatch.context() as m:  # the reference: each table whole before it is read
        m.setattr(Simulator, "_wait_tables",
                  lambda self, a, b: self._fill is not None and self._fill.wait_all())
        whole, ref = _run(p, [0.013, 0.067], update=_update(name))
    real = blocks._run

    def late(fn, args):
        time.sleep(0.003)
        real(fn, args)

    monkeypatch.setattr(blocks, "_run", late)
    monkeypatch.setattr(simulator, "_rows", lambda shape: np.full(shape, np.nan))
    parts, sim = _run(p, [0.013, 0.0071, 0.0299, 0.011, 0.019], update=_update(name))
    assert sim.nonfinite_steps == 0 and ref.nonfinite_steps == 0
    assert np.array_equal(whole.housing_accel, parts.housing_accel)
    assert np.array_equal(whole.shaft_accel, parts.shaft_accel)


def test_a_wandering_spin_axis_strikes_only_while_the_defect_is_on_the_track():
    """ball_defect.axis_sweep: the sine of the defect's latitude sweeps [-1, 1] at a rate
    that changes from sweep to sweep, uniform over time (a point at random on the sphere),
    0 at t = 0 (the defect on the track, where angle_deg places it); a meeting strikes only
    while it is within the defect's half-length on the ball's radius of the equator, so the
    impacts are those of the fixed axis at the times the defect is on the track."""
    rough = CWRU.with_updates({**BALL, "ball_defect.axis_sweep": 0.02,
                               "ball_defect.length": 0.5e-3})
    fixed, _ = _run(CWRU.with_updates({**BALL, "ball_defect.length": 0.5e-3}), [0.6])
    wander, sim = _run(rough, [0.6])
    fault = sim.derived.faults[0]
    assert fault.track_half == pytest.approx(0.25e-3 / (7.94e-3 / 2))
    t = np.linspace(0.0, 400.0, 400001)  # 20,000 sweeps
    u = np.array([fault.latitude(x) for x in t])
    assert u[0] == 0.0 and np.all(np.abs(u) <= 1.0)
    counts, _ = np.histogram(u, bins=10, range=(-1.0, 1.0))
    assert np.all(np.abs(counts / counts.mean() - 1.0) < 0.05)  # uniform (5 %, 40,000 each)
    on = np.mean(np.abs(u) <= fault.track_half)
    assert on == pytest.approx(fault.track_half, rel=0.05)
    # one clock for the run: a parameter change rebuilds the fault, not its sweeps
    clock = fault._clock
    sim.update({"radial_load": 250.0})
    sim.advance(0.001)
    assert sim.derived.faults[0]._clock is clock
    # the strikes: the fixed axis's meetings at the times the defect is on the track
    struck = np.array([abs(fault.latitude(x)) <= fault.track_half for x in fixed.impacts.t])
    assert 0 < struck.sum() < 0.3 * struck.size
    np.testing.assert_array_equal(wander.impacts.t, fixed.impacts.t[struck])


def test_rough_rolling_is_white_noise_following_the_cube_root_of_the_ball_load():
    """ball_defect.roughness sigma: the housing's acceleration gains white noise of density
    sigma ((m/s^2)/sqrt(Hz): rms sigma sqrt(1 / (2 dt))) where the ball is most loaded, as
    (Q / Q_max)^(1/3) elsewhere (a roughness through the Hertzian contact stiffness), none
    where the ball is unloaded (16 us from a loaded step); it does not act back on the
    dynamics (the difference of the runs is the noise alone)."""
    sigma = 0.02
    base = HEALTHY.with_updates({**BALL, "ball_defect.length": 0.1e-3})
    plain, _ = _run(base, [0.25])
    rough, sim = _run(base.with_updates({"ball_defect.roughness": sigma}), [0.25])
    noise = rough.housing_accel - plain.housing_accel
    np.testing.assert_array_equal(rough.shaft_accel, plain.shaft_accel)
    fault = sim.derived.faults[0]
    ang = np.remainder(rough.cage_angle + fault.ball * fault.spacing + np.pi,
                       2 * np.pi) - np.pi
    grid = np.linspace(-np.pi, np.pi, 721)
    q = np.array([fault.ball_force(float(a), fault.ball) for a in grid])
    load = np.interp(ang, grid, q) / q.max()
    # none where the ball is unloaded: the factor is computed every fault._every steps
    # (16 us) and linear in between, so a step within that of a loaded one may carry some
    near = np.convolve((load > 0.0).astype(float), np.ones(2 * fault._every + 1), "same")
    assert np.all(noise[near == 0.0] == 0.0) and np.mean(near == 0.0) > 0.1
    full = sigma * np.sqrt(0.5 / base.dt)
    top = load > 0.97
    assert np.std(noise[top] / full) == pytest.approx(1.0, rel=0.03)
    for lo, hi in ((0.2, 0.3), (0.5, 0.6)):
        sel = (load > lo) & (load < hi)
        ratio = np.std(noise[sel]) / np.std(noise[top])
        expected = np.sqrt(np.mean(np.cbrt(load[sel]) ** 2)) / np.sqrt(
            np.mean(np.cbrt(load[top]) ** 2))
        assert ratio == pytest.approx(expected, rel=0.05), (lo, hi)
        assert ratio > 1.2 * np.sqrt(np.mean(load[sel] ** 2))  # not in proportion to Q
    # white: neighbouring samples uncorrelated
    z = noise[top]
    assert abs(np.corrcoef(z[:-1], z[1:])[0, 1]) < 0.02


def test_rough_rolling_meets_the_load_that_turns_with_the_shaft():
    """With the rotor's forces on the bearing (forcing.bearing_share), the rough rolling
    meets the load the impacts meet (Strike.at: the resultant of F_r and the unbalance at
    the step's shaft angle, docs/model.md "The load an impact meets"): its noise divided by
    sigma sqrt(1 / (2 dt)) (Q / Q_top)^(1/3), Q the ball's load at its angle from the
    resultant's line under the resultant and Q_top the most loaded position's under F_r,
    is unit white noise within 3 % (the table's bilinear reading) wherever the ball carries
    a tenth of Q_top or more, and within 5 % in the quarter of the steps where the resultant
    is largest and in the quarter where it is smallest; read against the load under F_r
    alone, it is 10 % or more stronger in the first and weaker in the second."""
    sigma = 0.02
    base = HEALTHY.with_updates({**BALL, "ball_defect.length": 0.1e-3,
                                 "forcing.unbalance": 2e-3, "forcing.bearing_share": 1.0})
    plain, _ = _run(base, [0.25])
    rough, sim = _run(base.with_updates({"ball_defect.roughness": sigma}), [0.25])
    noise = rough.housing_accel - plain.housing_accel
    fault = sim.derived.faults[0]
    strike = fault.strike
    assert strike.varies
    t = rough.t0 + rough.dt * np.arange(len(rough))
    load, turn = strike.at(sim.schedule, t)
    assert load.max() > 1.5 * load.min()  # the unbalance's force is a good part of F_r
    ang = np.remainder(rough.cage_angle + fault.ball * fault.spacing + np.pi,
                       2 * np.pi) - np.pi
    top = max(fault.ball_force(float(a), fault.ball) for a in np.linspace(-np.pi, np.pi, 721))
    every = slice(None, None, 7)  # the load's solve at a seventh of the steps suffices
    q = np.array([fault.ball_force(float(a - b), fault.ball, float(f))
                  for a, b, f in zip(ang[every], turn[every], load[every])]) / top
    full = sigma * np.sqrt(0.5 / base.dt)
    sel = q > 0.1
    z = noise[every][sel] / (full * np.cbrt(q[sel]))
    assert sel.mean() > 0.2
    assert np.std(z) == pytest.approx(1.0, rel=0.03)
    # the load under F_r alone does not describe it where the resultant is far from F_r
    q0 = np.array([fault.ball_force(float(a), fault.ball) for a in ang[every]]) / top
    for far, side in ((load[every] > np.quantile(load, 0.75), 1.0),
                      (load[every] < np.quantile(load, 0.25), -1.0)):
        far &= sel & (q0 > 0.1)
        z0 = noise[every][far] / (full * np.cbrt(q0[far]))
        assert far.sum() > 200 and side * (np.std(z0) - 1.0) > 0.1, side
        assert np.std(noise[every][far] / (full * np.cbrt(q[far]))) == pytest.approx(
            1.0, rel=0.05)
