"""The bearing's quasi-static load following the rotor's force (forcing.load_following,
docs/model.md "The load that turns"): Eq. 22 under F_r + share x the shaft force, read by
every integration path."""

from pathlib import Path

import numpy as np
import pytest
from numba import njit
from scipy import signal

from bearing_sim_ros.config.scenario import load_scenario
from bearing_sim_ros.physics.derived import derive
from bearing_sim_ros.physics.kernels.quasi_static import (
    coefficients_at,
    quasi_static_at,
    shift_at,
    shift_scales,
    shift_weights,
)
from bearing_sim_ros.physics.kernels.simd import shift_row
from bearing_sim_ros.physics.simulator import Simulator, _shift_table

CONFIG = Path(__file__).resolve().parents[2] / "config"
#: the CWRU rig with a 0.021 in outer-race defect at 6:00 and a rotor force of 106 N at
#: 1797 rpm, half of it on this bearing: the load turns between -3 and 103 N (the share and
#: the load given here, whatever the CWRU files' block)
STRONG = ["forcing.unbalance=3e-3", "defect.length=0.0005334", "forcing.bearing_share=0.5",
          "radial_load=50"]


def _model(*extra: str):
    return load_scenario([str(CONFIG / "cwru_6205_outer_race.yaml")], list(extra)).model


def _scratch(n):
    return np.empty(n), np.empty(n), np.empty(n)


def test_share_only_in_the_rig_and_when_asked():
    model = _model()
    assert derive(model).dynamics.share == model.forcing.bearing_share > 0.0
    assert derive(_model("forcing.load_following=false")).dynamics.share == 0.0
    assert derive(_model("forcing.unbalance=0")).dynamics.share == 0.0  # no force: no table
    assert derive(_model("formulation=grounded")).dynamics.share == 0.0


@pytest.mark.parametrize("psi", [0.0, 0.31, 1.9, 4.0])
@pytest.mark.parametrize("load", [5.0, 60.0, 250.0])
def test_a_negative_load_is_the_mirrored_positive_one(psi, load):
    """Eq. 22 under -F with the balls at psi is Eq. 22 under F with the balls at psi + pi,
    the approach negated (x cos psi_i - o_i is the same); the preloaded CWRU bearing, whose
    balls on both sides carry load, so both branches of the solver are used."""
    k = derive(_model("defect.enabled=false")).bearing
    n = k.n_balls
    down = quasi_static_at(psi + np.pi, k, load, -1.0, *_scratch(n))
    up = quasi_static_at(psi, k, -load, -1.0, *_scratch(n))
    assert up[0] == pytest.approx(-down[0], rel=1e-9)
    assert up[1] == pytest.approx(down[1], rel=1e-9)  # K_b
    assert up[3] == down[3]  # N_LZ
    # and the balance of Eq. 22 holds with the sign: sum F_i cos psi_i = -F
    cosv, offv, knv = _scratch(n)
    quasi_static_at(psi, k, -load, -1.0, cosv, offv, knv)
    d = np.clip(up[0] * cosv - offv, 0.0, None)
    assert np.sum(knv * d ** 1.5 * cosv) == pytest.approx(-load, rel=1e-9)


def test_shift_table_against_eq22_at_the_load():
    """The table's c0 (x_q) and c1 (K_b) shifts against Eq. 22 solved directly under the
    load, at random phases and loads over the table's range, half of them with a ball in
    the 0.021 in defect. Measured 2026-12-21: x_q's error 0.5 % of its largest shift
    (max) outside the defect, 1.8 % inside (the entry's K_n jump, linear over 4 rows),
    0.13 % rms; K_b's 1.7 % rms of its largest shift. Tolerances: 1 %, 3 %, 0.3 %, 3 %."""
    d = derive(_model(*STRONG))
    k, dyn = d.bearing, d.dynamics
    t = _shift_table(k, dyn, 18600)
    shift, n_shift, lmin, lstep = t["shift"], t["n_shift"], t["load_min"], t["load_step"]
    assert dyn.share == 0.5
    assert lmin == pytest.approx(-0.5 * 3e-3 * (2 * np.pi * 1797 / 60) ** 2, rel=1e-12)
    sc = shift_scales(n_shift, k.spacing, lstep, lmin)
    rng = np.random.default_rng(7)
    n = k.n_balls
    rows = {False: [], True: []}
    row = np.zeros((1, 4))
    for trial in range(1200):
        inside = bool(trial % 2)
        psi = ((k.outer.entry[0] + rng.uniform(0.0, k.outer.theta_d)) % k.spacing if inside
               else rng.uniform(0.0, k.spacing))
        load = rng.uniform(lmin, -lmin)
        at = coefficients_at(psi, k, dyn, k.radial_load + load, -1.0, *_scratch(n))
        base = coefficients_at(psi, k, dyn, k.radial_load, -1.0, *_scratch(n))
        got = shift_at(shift, sc, psi, load, row)
        rows[inside].append((got[0], at[0] - base[0], got[1], at[1] - base[1]))
    out, ins = np.array(rows[False]), np.array(rows[True])
    both = np.concatenate([out, ins])
    big_x, big_k = np.abs(both[:, 1]).max(), np.abs(both[:, 3]).max()
    assert big_x > 1e-6  # a shift of the order of a micrometre: the test is not empty
    assert np.abs(out[:, 0] - out[:, 1]).max() < 0.01 * big_x
    assert np.abs(ins[:, 0] - ins[:, 1]).max() < 0.03 * big_x
    assert np.sqrt(np.mean((both[:, 0] - both[:, 1]) ** 2)) < 0.003 * big_x
    assert np.sqrt(np.mean((both[:, 2] - both[:, 3]) ** 2)) < 0.03 * big_k


@njit(cache=False)
def _vector_lookups(shift, sc, psis, loads, weights, vector):
    for m in range(psis.shape[0]):
        j, w, i, wa, wb, wc, wd = shift_weights(shift, sc, psis[m], loads[m])
        weights[m, 0], weights[m, 1], weights[m, 2] = j, i, w
        weights[m, 3], weights[m, 4], weights[m, 5], weights[m, 6] = wa, wb, wc, wd
        shift_row(shift, j, i, w, wa, wb, wc, wd, vector, m)


def test_the_vector_lookup_is_the_scalar_formula_bit_for_bit():
    """simd.shift_row (every lookup of the shift table: the map kernel's and shift_at's)
    against the Catmull-Rom formula column by column in numpy, in the same order and
    without fused multiply-adds: (wa s[j, i] + wb s[j, i + 1]) + (wc s[j, i + 2] + wd s[j,
    i + 3]) at rows j and j + 1, then a + w (b - a); the same bits at 20000 random phases
    and loads over and beyond the table's range (its ends extended); the fourth column
    stays 0."""
    d = derive(_model(*STRONG))
    t = _shift_table(d.bearing, d.dynamics, 18600)
    sh = t["shift"]
    sc = shift_scales(t["n_shift"], d.bearing.spacing, t["load_step"], t["load_min"])
    rng = np.random.default_rng(3)
    n = 20000
    psis = rng.uniform(-1.0, 2.0 * np.pi + 1.0, n)
    loads = rng.uniform(1.2 * t["load_min"], -1.2 * t["load_min"], n)
    weights, vector = np.zeros((n, 7)), np.full((n, 4), np.nan)
    _vector_lookups(sh, sc, psis, loads, weights, vector)
    j, i = weights[:, 0].astype(int), weights[:, 1].astype(int)
    w, wa, wb, wc, wd = (weights[:, q, None] for q in range(2, 7))

    def weighted(r):
        return (wa * sh[r, i] + wb * sh[r, i + 1]) + (wc * sh[r, i + 2] + wd * sh[r, i + 3])

    a, b = weighted(j), weighted(j + 1)
    scalar = a + w * (b - a)
    assert np.abs(scalar[:, 0]).max() > 1e-6  # shifts of a micrometre: not an empty test
    assert np.array_equal(vector[:, :3], scalar[:, :3])
    assert np.all(vector[:, 3] == 0.0)


def _run(model, method, seconds, record="accel"):
    sim = Simulator(model, method=method, record=record)
    sim.cage_angle_output = True
    sim.shaft_angle_output = 1
    return sim, sim.advance(seconds)


def test_the_rings_follow_eq22_under_the_turned_load():
    """The healthy rig under the strong rotor force, no slip: the rings' relative approach
    x_s - x_h follows Eq. 22's x_q under F_r + share x the force at each step (the
    housing carries the load: its 1X force is slow against the rig's modes); with
    load_following off it stays at x_q under F_r. Measured 2026-12-21: 0.2 % of the
    approach's 1.48 um swing over the turn (max), 0.06 % of it without. Tolerance: 1 %."""
    extra = [*STRONG, "defect.enabled=false", "slip.std=0", "bearing.ball_size_spread=0"]
    swings = {}
    for follow in ("true", "false"):
        model = _model(*extra, f"forcing.load_following={follow}")
        d = derive(model)
        sim, c = _run(model, "linear_map", 0.12, record="all")
        k, dyn = d.bearing, d.dynamics
        sel = np.arange(int(0.05 / model.dt), c.housing_disp.size, 997)
        th, psi = c.shaft_angle[sel], c.cage_angle[sel]
        force = dyn.f1_re * np.cos(th) - dyn.f1_im * np.sin(th)
        n = k.n_balls
        want = np.array([coefficients_at(p, k, dyn, k.radial_load + dyn.share * f, -1.0,
                                         *_scratch(n))[0] for p, f in zip(psi, force)])
        got = c.shaft_disp[sel] - c.housing_disp[sel]
        swing = want.max() - want.min()
        swings[follow] = got.max() - got.min()
        if follow == "true":
            assert swing > 5e-7
            assert np.abs(got - want).max() < 0.01 * swing
    assert swings["false"] < 0.01 * swings["true"]


def _bands(a, fs):
    sos = signal.butter(4, [2e3, 4.5e3], "band", fs=fs, output="sos")
    f, p = signal.welch(a, fs=fs, nperseg=1 << 14)
    low = np.sqrt(np.sum(p[f < 2e3]) * (f[1] - f[0]))
    return np.sqrt(np.mean(a ** 2)), np.sqrt(np.mean(signal.sosfiltfilt(sos, a) ** 2)), low


@pytest.mark.parametrize("scenario", ["cwru_6205_outer_race", "cwru_6205_inner_race"])
def test_fast_paths_against_the_reference_under_the_turned_load(scenario):
    """The 0.021 in outer race and the inner race (its windows' tables solved under the
    turned load) under the strong rotor force: the fast path and the explicit path (tables
    at F_r, the shift table, the stiffness's shift on the state) against the reference
    path (Eq. 22 under the turned load at every stage), 0.2 s after 20 ms. Measured
    2026-12-21, outer race: rms 0.4 %, the 2-4.5 kHz band 0.1 %, below 2 kHz 0.6 % (with
    K_b at F_r, before the stiffness's shift: 17 %, 13 %, 30 %); inner race 0.1 %.
    Tolerance 2 %."""
    model = load_scenario([str(CONFIG / f"{scenario}.yaml")],
                          [*STRONG, "bearing.ball_size_spread=0"]).model
    fs = 1.0 / model.dt
    skip = int(0.02 * fs)
    ref = _bands(_run(model, "direct", 0.22)[1].housing_accel[skip:], fs)
    for method in ("linear_map", "explicit"):
        got = _bands(_run(model, method, 0.22)[1].housing_accel[skip:], fs)
        np.testing.assert_allclose(got, ref, rtol=0.02)


def test_turned_load_samples_do_not_depend_on_the_chunks():
    model = _model(*STRONG)
    one = Simulator(model, record="accel").advance(0.05).housing_accel
    sim = Simulator(model, record="accel")
    parts = [sim.advance(0.0071).housing_accel for _ in range(7)]
    parts.append(sim.advance(0.05 - 7 * 0.0071).housing_accel)
    cut = np.concatenate(parts)
    assert cut.size == one.size
    assert np.array_equal(cut, one)


def test_the_start_is_at_rest_under_the_turned_load():
    """The healthy rig under the strong rotor force starts at rest under F_r + share x the
    force at step 0 (Eq. 22 under it, the support carrying the rest): its first 10 ms ring
    as the running signal does. Measured 2026-12-21: 0.038 against 0.036 m/s^2 rms; from
    F_r's rest it was 14.0, 390x. Tolerance: 1.5x."""
    model = _model(*STRONG, "defect.enabled=false", "slip.std=0")
    a = Simulator(model, record="accel").advance(0.12).housing_accel
    n = int(round(0.01 / model.dt))
    first, running = (np.sqrt(np.mean(x ** 2)) for x in (a[:n], a[-2 * n:]))
    assert running > 0.0
    assert first < 1.5 * running
