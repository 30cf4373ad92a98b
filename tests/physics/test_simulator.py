"""Simulator: exact continuation, determinism, fast path = direct path, convergence,
runtime changes and impact timing (Fig. 16)."""

import numpy as np
import pytest
from numba import njit

from bearing_sim_ros.errors import ParameterError
from bearing_sim_ros.physics.kinematics import kinematics
from bearing_sim_ros.physics.output import ARRAYS, Chunk
from bearing_sim_ros.physics.parameters import ModelParameters
from bearing_sim_ros.physics.simulator import Simulator

DEFAULT = ModelParameters()
HEALTHY = DEFAULT.with_updates({"defect.enabled": False})


def assert_chunks_equal(a: Chunk, b: Chunk) -> None:
    assert a.step0 == b.step0 and len(a) == len(b)
    for name in ARRAYS:
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)
    for name in ("t", "ball", "force", "x_cmax", "velocity", "duration"):
        np.testing.assert_array_equal(getattr(a.impacts, name), getattr(b.impacts, name))


def test_one_second_in_one_chunk_equals_1000_chunks():
    whole = Simulator(DEFAULT).advance(1.0)
    sim = Simulator(DEFAULT)
    parts = Chunk.concatenate([sim.advance(1e-3) for _ in range(1000)])
    assert len(whole) == 2_000_000 and len(whole.impacts) == 64
    assert_chunks_equal(whole, parts)


def test_irregular_chunks_equal_too():
    rng = np.random.default_rng(3)
    sizes = rng.integers(1, 9000, size=40)
    whole = Simulator(DEFAULT).step(int(sizes.sum()))
    sim = Simulator(DEFAULT)
    assert_chunks_equal(whole, Chunk.concatenate([sim.step(int(n)) for n in sizes]))


def test_deterministic():
    a = Simulator(DEFAULT).advance(0.03)
    b = Simulator(DEFAULT).advance(0.03)
    assert_chunks_equal(a, b)


def _rel_rms(a, b):
    return float(np.sqrt(np.mean((a - b) ** 2)) / np.std(a))


def assert_n_lz_agrees(a, d):
    """Equal but within one step of a switch (the table's N_LZ is its nearest grid phase)."""
    changes = np.flatnonzero(np.diff(d.n_lz.astype(int)))
    for i in np.flatnonzero(a.n_lz != d.n_lz):
        assert np.min(np.abs(changes - i)) <= 1


def test_table_path_equals_direct_solve_healthy():
    # the table path interpolates Eq. 22's solution between phases dt/2 apart and each
    # step's linear RK4 map between phases one step apart
    a = Simulator(HEALTHY).advance(0.04)
    d = Simulator(HEALTHY, method="direct").advance(0.04)
    assert _rel_rms(d.housing_accel, a.housing_accel) < 1e-4
    assert _rel_rms(d.shaft_accel, a.shaft_accel) < 1e-3
    assert_n_lz_agrees(a, d)
    np.testing.assert_allclose(a.housing_disp, d.housing_disp, rtol=0, atol=1e-13)


def test_table_path_equals_direct_solve_defective():
    # the defect edge changes K_n in a step: interpolation smears it over one grid
    # cell, which is the same size as the time-step error (see dt halving below)
    a = Simulator(DEFAULT).advance(0.04)
    d = Simulator(DEFAULT, method="direct").advance(0.04)
    assert _rel_rms(d.housing_accel, a.housing_accel) < 1e-2
    assert _rel_rms(d.shaft_accel, a.shaft_accel) < 5e-2
    assert_n_lz_agrees(a, d)
    np.testing.assert_array_equal(a.impacts.t, d.impacts.t)


@pytest.mark.parametrize("params,tol", [(HEALTHY, 1e-4), (DEFAULT, 1e-2)])
def test_halving_dt_changes_nothing(params, tol):
    a = Simulator(params).advance(0.04)
    b = Simulator(params.with_updates({"dt": 2.5e-7})).advance(0.04)
    assert _rel_rms(a.housing_accel, b.housing_accel[::2][: len(a)]) < tol


def test_starts_at_quasi_static_equilibrium():
    c = Simulator(HEALTHY).advance(0.002)
    # no start-up transient: the accelerations stay at the varying-compliance level
    assert np.abs(c.housing_accel).max() < 1.0
    assert c.shaft_disp[0] == pytest.approx(-100.0 / DEFAULT.structure.shaft_stiffness)


def test_runtime_change_keeps_state_continuous():
    sim = Simulator(DEFAULT)
    sim.advance(0.02)
    before = sim.state
    sim.update({"radial_load": 500.0, "speed_rpm": 1800.0})
    np.testing.assert_array_equal(sim.state, before)
    c = sim.advance(0.001)
    assert c.housing_disp[0] == before[2] and c.shaft_vel[0] == before[1]
    # cage angle continues without a jump at the new speed
    w = kinematics(1800.0, 32.94e-3, 8.7e-3, 7).cage_speed
    assert c.cage_angle[1] - c.cage_angle[0] == pytest.approx(w * 5e-7, rel=1e-9)


def test_bad_runtime_change_changes_nothing():
    sim = Simulator(DEFAULT)
    sim.advance(0.005)
    params, state = sim.params, sim.state
    with pytest.raises(ParameterError, match="radial_load"):
        sim.update({"radial_load": -1.0})
    with pytest.raises(ParameterError, match="dt"):
        sim.update({"dt": 2.5e-7})
    assert sim.params == params
    np.testing.assert_array_equal(sim.state, state)
    ref = Simulator(DEFAULT)
    ref.advance(0.005)
    assert_chunks_equal(sim.advance(0.002), ref.advance(0.002))


def test_defect_onset_mid_run():
    sim = Simulator(HEALTHY)
    assert len(sim.advance(0.05).impacts) == 0
    sim.update({"defect.enabled": True})
    assert len(sim.advance(0.05).impacts) == 3  # 0.05 s x BPFO 64.4 Hz


def test_impacts_repeat_at_bpfo():
    c = Simulator(DEFAULT).advance(0.5)
    period = kinematics(1500.0, 32.94e-3, 8.7e-3, 7).ball_pass_period
    np.testing.assert_allclose(np.diff(c.impacts.t), period, rtol=1e-9)
    # each ball in turn: 7, 6, 5, ... (ball 1 starts on the load line, defect ahead)
    assert list(c.impacts.ball[:8]) == [1, 7, 6, 5, 4, 3, 2, 1]


def test_fig16_event_times_paper_calibration():
    # Fig. 16 (100 N, 1500 rpm, defect at 30 deg): N_LZ rises 1 -> 2 at t = 0.0517 s,
    # a ball enters the defect at 0.0552 s and strikes its trailing edge at 0.0556 s.
    p = DEFAULT.with_updates({"contact.calibration": "paper"})
    sim = Simulator(p)
    c = sim.advance(0.06)
    t, n = c.t, c.n_lz.astype(int)
    rises = t[1:][(np.diff(n) > 0)]
    assert np.min(np.abs(rises - 0.0517)) < 1e-4
    m = sim.derived
    o = m.outer_race
    entry = (o.center - o.geometry.theta_d / 2 + 3 * m.spacing) / m.kin.cage_speed
    assert entry == pytest.approx(0.0552, abs=1e-4)
    # the defect ball unloads while it sinks: N_LZ drops 2 -> 1 between entry and impact
    window = (t > entry) & (t < 0.0557)
    assert n[window].min() == 1
    assert np.any(np.abs(c.impacts.t - 0.0556) < 1e-4)


@pytest.mark.parametrize("params,tol,atol", [(HEALTHY, 1e-5, 1e-11), (DEFAULT, 1e-2, 1e-9)])
def test_map_equals_explicit_rk4_on_the_same_table(params, tol, atol):
    # each step's linear map M y + g is the RK4 step itself: against the explicit loop on
    # the same coefficient table they differ only by the map's interpolation (and, with
    # the defect, where K_n steps at the edge)
    a = Simulator(params).advance(0.04)
    ref = Simulator(params, method="explicit").advance(0.04)
    assert _rel_rms(ref.housing_accel, a.housing_accel) < tol
    np.testing.assert_allclose(ref.housing_disp, a.housing_disp, rtol=0, atol=atol)


def test_record_accel_only_matches_full():
    full = Simulator(DEFAULT).advance(0.01)
    lean = Simulator(DEFAULT, record="accel").advance(0.01)
    np.testing.assert_array_equal(full.housing_accel, lean.housing_accel)
    assert lean.housing_disp is None and lean.squeeze_damping is None


@pytest.mark.parametrize("upd,tol", [({}, 2.4e-3), ({"defect.enabled": False}, 5e-5)])
def test_a_longer_step_at_a_low_daq_rate_stays_within_the_convergence_figures(upd, tol):
    """dt = 2 us (4x the paper's) for offline runs at 51.2 kHz: the DAQ's filter removes the
    band of the longer step's errors, so the housing channel stays within the convergence
    figure of halving dt in docs/validation.md (2.4e-3 relative RMS with the defect; healthy
    measured 1e-5, bounded at 5e-5) of the paper's step (benchmarks/bench_dt.py)."""
    from bearing_sim_ros.config.scenario import scenario_from_flat
    from bearing_sim_ros.stream.sample_stream import SampleStream

    out = []
    for dt in (5e-7, 2e-6):
        sc = scenario_from_flat({**upd, "daq_rate": 51200.0, "dt": dt})
        st = SampleStream(sc.model, sc.daq, max_block_samples=sc.node.max_block_samples)
        out.append(np.concatenate([b.rows["housing_accel"].astype(np.float64)
                                   for bs, _ in st.run(0.25, 40000) for b in bs]))
    ref, x = out
    assert x.size == ref.size == 12800
    err = np.sqrt(np.mean((x - ref) ** 2) / np.mean(ref ** 2))
    assert err <= tol, err


@pytest.mark.parametrize("forcing", [0.0, 1e-3])
def test_map_kernel_applies_the_interpolated_map(forcing):
    """kernels/linear_map.map_run (the vector block of kernels/simd.py: M by its diagonals,
    each product a sum of lane-rotated states) applies the interpolated map. Against the
    row interpolated and applied in numpy (M read back from the diagonal layout), step by
    step over 3000 steps of the default defective case (the outer race in the table), and
    with an unbalance (the forced block: the unit response times the force at the step's
    middle, the force at the step start in a_s): the states agree to 1e-10 (rounding of a
    different order of operations, carried over the steps), the accelerations (against
    equations.rows and accel) to 1e-9 of their range (a_h is a difference of large ball
    forces), N_LZ and C_e (the full outputs) exactly."""
    from bearing_sim_ros.physics.kernels import equations
    from bearing_sim_ros.physics.kernels.linear_map import _rotations, map_run
    from bearing_sim_ros.physics.kernels.quasi_static import shaft_force
    from bearing_sim_ros.physics.kernels.simd import MATRIX_COLUMNS
    from bearing_sim_ros.physics.kernels.types import Outputs

    sim = Simulator(ModelParameters().with_updates({"forcing.unbalance": forcing}),
                    record="all")
    sim.advance(0.002)
    d, tab = sim.derived, sim.tables
    dyn = d.dynamics
    assert (dyn.forced != 0) == (forcing > 0)
    n0, n = sim.step_index, 3000
    ph = sim.schedule.phase(n0, n)
    out = Outputs(True, *(np.empty(n) for _ in range(6)), np.empty(n, dtype=np.int8),
                  np.empty(n))
    y0 = np.concatenate([sim.state, [0.0]])
    y = y0.copy()
    map_run(y, 0, n, n0, ph, dyn, tab, out, _rotations(ph.ws_dt))
    # the reference: the row interpolated, then applied
    state = y0[:4].copy()
    scale = tab.n_map / tab.spacing
    a_s, a_h = np.empty(n), np.empty(n)
    for k in range(n):
        np.testing.assert_allclose([out.xs[k], out.vs[k], out.xh[k], out.vh[k]], state,
                                   rtol=1e-10, atol=1e-11 * np.abs(state).max())
        u = (ph.psi_ref + ph.w_dt * (n0 + k - ph.n_ref)) * scale
        u -= tab.n_map * np.floor(u / tab.n_map)
        j = min(int(u), tab.n_map - 1)
        w = u - j
        row = tab.maps[j] + w * (tab.maps[j + 1] - tab.maps[j])
        assert out.n_lz[k] == tab.maps[j if w < 0.5 else j + 1, 23]
        assert out.ce[k] == pytest.approx(row[22], rel=1e-15)
        r = equations.rows(dyn, row[20], row[21], row[22], 0.0,
                           shaft_force(ph, dyn, float(n0 + k)))
        a_s[k], a_h[k] = equations.accel(r, *state)
        state = row[MATRIX_COLUMNS] @ state + row[16:20]
        if forcing:
            unit = tab.forced[j] + w * (tab.forced[j + 1] - tab.forced[j])
            state = state + shaft_force(ph, dyn, n0 + k + 0.5) * unit
    np.testing.assert_allclose(y[:4], state, rtol=1e-10, atol=1e-11 * np.abs(state).max())
    np.testing.assert_allclose(out.a_h, a_h, rtol=0, atol=1e-9 * np.ptp(a_h))
    np.testing.assert_allclose(out.a_s, a_s, rtol=0, atol=1e-9 * np.ptp(a_s))


@pytest.mark.parametrize("forced", [False, True])
@pytest.mark.parametrize("formulation", ["rig", "grounded", "paper"])
def test_vector_block_equals_the_equations(formulation, forced):
    """kernels/simd.advance_block on a random table (states of 10 um and 1 mm/s, M of 0.1,
    coefficients of the tables' size, random rows and weights; with a shaft force of 50 N
    and a random unit response): each step's state is M y + g (+ f_mid u) of the rows
    interpolated, within 1e-15 of its size (fused multiply-adds in another order); its C_e
    column 22 interpolated; a_s, a_h equal equations.rows + accel with fimp = 0 (c0, c1, c2
    interpolated) for every formulation to 1e-12 of the largest term; N_LZ the nearer
    row's."""
    from bearing_sim_ros.physics.kernels import equations
    from bearing_sim_ros.physics.kernels.simd import (
        MAP_BLOCK,
        MAP_COLUMNS,
        MATRIX_COLUMNS,
        advance_block,
        advance_block_forced,
    )
    from bearing_sim_ros.physics.kernels.types import Outputs

    dyn = Simulator(ModelParameters().with_updates({"formulation": formulation})).derived.dynamics
    rng = np.random.default_rng(3)
    n_rows, nb = 9, 200
    maps = np.empty((n_rows + 1, MAP_COLUMNS))
    maps[:, :16] = rng.normal(0, 0.1, (n_rows + 1, 16))
    maps[:, 16:20] = rng.normal(0, 1, (n_rows + 1, 4)) * [1e-5, 1e-3, 1e-5, 1e-3]
    maps[:, 20] = rng.uniform(0, 2e-5, n_rows + 1)
    maps[:, 21] = rng.uniform(1e7, 1e8, n_rows + 1)
    maps[:, 22] = rng.uniform(0, 1e3, n_rows + 1)
    maps[:, 23] = rng.integers(0, 9, n_rows + 1)
    rows = rng.integers(0, n_rows, nb)
    weights = rng.uniform(0, 1, nb)
    unit = rng.normal(0, 1e-9, (n_rows + 1, 4))
    fb = np.zeros((2, MAP_BLOCK))  # the forces at the steps' start (row 0), middle (row 1)
    if forced:
        fb[:, :nb] = rng.normal(0, 50, (2, nb))
    y = np.array([1e-5, -1e-3, 2e-5, 5e-4])
    y0 = y.copy()
    kc = np.array((dyn.static_s, dyn.static_h, dyn.ks, dyn.cs, dyn.kh, dyn.ch, dyn.inv_ms,
                   dyn.inv_mh))
    out = Outputs(True, *(np.full(nb + 3, -1.0) for _ in range(6)),
                  np.zeros(nb + 3, dtype=np.int8), np.full(nb + 3, -1.0))
    block = advance_block_forced if forced else advance_block

    @njit
    def run(*args):  # an intrinsic is called from compiled code
        block(*args)

    run(maps, rows, weights, nb, y, kc, out, 3, unit, fb)
    state = y0
    scale = 1e8 * 1e-4 * max(dyn.inv_ms, dyn.inv_mh) + abs(dyn.static_s) * dyn.inv_ms
    for b in range(nb):
        j, w, k = rows[b], weights[b], 3 + b
        row = maps[j] + w * (maps[j + 1] - maps[j])
        got = np.array([out.xs[k], out.vs[k], out.xh[k], out.vh[k]])
        np.testing.assert_allclose(got, state, rtol=0, atol=1e-15 * np.abs(state).max())
        assert out.ce[k] == pytest.approx(row[22], rel=1e-15)
        ref = equations.accel(equations.rows(dyn, row[20], row[21], row[22], 0.0, fb[0, b]),
                              *got)
        np.testing.assert_allclose((out.a_s[k], out.a_h[k]), ref, rtol=0, atol=1e-12 * scale)
        assert out.n_lz[k] == maps[j if w < 0.5 else j + 1, 23]
        state = row[MATRIX_COLUMNS] @ got + row[16:20]
        if forced:
            state = state + fb[1, b] * (unit[j] + w * (unit[j + 1] - unit[j]))
    np.testing.assert_allclose(y, state, rtol=0, atol=1e-15 * np.abs(state).max())
    # nothing before the offset is touched
    assert np.all(out.n_lz[:3] == 0) and np.all(out.a_h[:3] == -1.0) and np.all(out.xs[:3] == -1)
