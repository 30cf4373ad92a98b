"""The fast path: each RK4 step applied as its tabulated linear map.

Between impact pulses the equations are linear in the state once the quasi-static
coefficients are known, and at steady conditions those repeat with the ball spacing, so
one RK4 step is y_{n+1} = M y_n + g with M, g depending only on the cage phase at which
the step starts. They are tabulated over one ball spacing (:func:`build_map`) and
interpolated; steps during an impact pulse are integrated by the explicit RK4.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..schedule import cage_angle_of, shaft_angle, shaft_angle_of
from . import equations
from .quasi_static import (
    interpolate,
    interpolate_scaled,
    shift_at,
    shift_scales,
    shift_weights,
    window_at,
    window_row,
)
from .rk4 import pulse_at, step_linear
from .simd import (
    MAP_BLOCK,
    SHIFT_EVERY,
    advance_block,
    advance_block_forced,
    advance_block_loaded,
    shift_row,
)

#: fast-math of the loops around the vector block (simd.py): no reassociation
FLAGS = {"nnan", "ninf", "nsz", "arcp", "contract", "afn"}



@njit(cache=True)
def _unforced(r):
    return (0.0, r[1], r[2], r[3], r[4], 0.0, r[6], r[7], r[8], r[9])


@njit(cache=True)
def _unit_shaft_force(dyn, u):
    return (dyn.inv_ms, u[1], u[2], u[3], u[4], 0.0, u[6], u[7], u[8], u[9])


@njit(cache=True)
def _unit_housing_force(dyn, u):
    return (0.0, u[1], u[2], u[3], u[4], dyn.inv_mh, u[6], u[7], u[8], u[9])


@njit(cache=True, nogil=True)
def build_map(dyn, tab, w_dt, dt, j0, j1):
    """Fill rows j0 .. j1 - 1 of ``tab.maps`` (n_map + 1, MAP_COLUMNS): for a step starting
    at cage phase j phi_s / n_map, the RK4 step as a linear map y_next = M y + g (M, g are
    the RK4 step applied to the unit vectors and to zero; M by its diagonals, the layout of
    simd.py), and c0, c1, c2, N_LZ at the step start; with a shaft force, ``tab.forced`` the
    step's response to a unit force on the shaft held over the step (and with a load that
    follows it, ``tab.between`` the same for a unit force between the rings: + on the
    housing, - on the shaft). Without impact force:
    steps with a pulse are integrated explicitly."""
    out, n_map, forced = tab.maps, tab.n_map, tab.forced
    table, n_grid, spacing = tab.table, tab.n_grid, tab.spacing
    col = np.int64(0)  # not the literal 0: interpolate compiled once (see integrate_map)
    for j in range(j0, j1):  # rows j0 .. j1 - 1, each its own
        psi = j * spacing / n_map
        c1 = interpolate(table, n_grid, spacing, psi, col)
        cm = interpolate(table, n_grid, spacing, psi + 0.5 * w_dt, col)
        ce = interpolate(table, n_grid, spacing, psi + w_dt, col)
        r1 = equations.rows(dyn, c1[0], c1[1], c1[2], 0.0, 0.0)
        rm = equations.rows(dyn, cm[0], cm[1], cm[2], 0.0, 0.0)
        re = equations.rows(dyn, ce[0], ce[1], ce[2], 0.0, 0.0)
        g = step_linear(0.0, 0.0, 0.0, 0.0, r1, rm, re, dt)
        u1, um, ue = _unforced(r1), _unforced(rm), _unforced(re)
        if dyn.forced:
            bf = step_linear(0.0, 0.0, 0.0, 0.0, _unit_shaft_force(dyn, u1),
                             _unit_shaft_force(dyn, um), _unit_shaft_force(dyn, ue), dt)
            for r in range(4):
                forced[j, r] = bf[r]
            if dyn.share != 0.0:  # a load that follows the shaft force (only with one)
                bh = step_linear(0.0, 0.0, 0.0, 0.0, _unit_housing_force(dyn, u1),
                                 _unit_housing_force(dyn, um), _unit_housing_force(dyn, ue),
                                 dt)
                for r in range(4):
                    tab.between[j, r] = bh[r] - bf[r]
        for i in range(4):
            e = step_linear(1.0 if i == 0 else 0.0, 1.0 if i == 1 else 0.0,
                            1.0 if i == 2 else 0.0, 1.0 if i == 3 else 0.0, u1, um, ue, dt)
            for r in range(4):  # M[r, i] on diagonal (i - r) % 4
                out[j, 4 * ((i - r) % 4) + r] = e[r]
        for r in range(4):
            out[j, 16 + r] = g[r]
        out[j, 20] = c1[0]
        out[j, 21] = c1[1]
        out[j, 22] = c1[2]
        out[j, 23] = c1[3]


@njit(cache=True, nogil=True)
def block_angles(ph, n_first, nb, angs, ramp):
    """The cage angle (schedule.cage_angle_of) of steps n_first .. n_first + nb - 1 into angs, the
    same values: the step counts as floats, ``ramp`` = 0, 1, 2, ... (at least nb; a float of
    an integer below 2^53 is exact, so (n_first - n_ref) + ramp[b] is the float of n -
    n_ref, and the loops vectorise: an int64 to double conversion per step does not), and
    with slip the steps of one knot in a loop of their own. The phase's fields are read once
    (a tuple's array field counts a reference at every read)."""
    psi_ref, w_dt, n_ref, w_acc, slip = ph.psi_ref, ph.w_dt, ph.n_ref, ph.w_acc, ph.slip
    m0 = float(n_first - n_ref)
    if w_acc == 0.0 and slip == 0.0:
        for b in range(nb):
            angs[b] = psi_ref + w_dt * (m0 + ramp[b])
        return
    cum, xi, k_steps, knot0, u_ref = ph.cum, ph.xi, ph.knot_steps, ph.knot0, ph.u_ref
    if w_acc == 0.0:  # slip alone
        f0 = float(n_first)
        b = 0
        while b < nb:
            k = (n_first + b) // k_steps
            end = min(nb, (k + 1) * k_steps - n_first)
            ii = k - knot0
            c_k, x_k, base = cum[ii], xi[ii], float(k * k_steps)
            for q in range(b, end):
                u = c_k + x_k * ((f0 + ramp[q]) - base)
                angs[q] = psi_ref + w_dt * (m0 + ramp[q]) + w_dt * slip * (u - u_ref)
            b = end
        return
    k = n_first // k_steps
    nxt = (k + 1) * k_steps
    for b in range(nb):
        n = n_first + b
        psi = psi_ref + w_dt * (n - n_ref)
        m = n - n_ref
        psi += 0.5 * w_acc * m * m
        if slip != 0.0:
            while n >= nxt:
                k += 1
                nxt += k_steps
            ii = k - knot0
            u = cum[ii] + xi[ii] * (float(n) - k * k_steps)
            psi += w_dt * slip * (u - u_ref)
        angs[b] = psi


@njit(cache=True, nogil=True)
def shaft_angles(ph, first, stride, out):
    """The shaft angle (rad) at absolute steps first, first + stride, ... into out."""
    th_ref, ws_dt, ws_acc, n_ref = ph.th_ref, ph.ws_dt, ph.ws_acc, ph.n_ref
    for b in range(out.shape[0]):
        m = float(first + b * stride - n_ref)
        out[b] = th_ref + ws_dt * m + 0.5 * ws_acc * m * m


#: steps between exact evaluations of the shaft angle in :func:`block_forces`
ANCHOR = 256


@njit(cache=True)
def _rotations(ws_dt):
    """Column k: cos, sin of k omega_s dt and of 2 k omega_s dt (rows 0-3), and of the same
    at k + 1/2 (rows 4-7), k = 0 .. ANCHOR - 1: the shaft force's 1X and 2X phasors turned
    from an anchor to a step's start and middle (a row per value: contiguous for the loop
    of block_forces)."""
    r = np.empty((8, ANCHOR))
    for k in range(ANCHOR):
        for c, a in ((0, k * ws_dt), (4, (k + 0.5) * ws_dt)):
            r[c, k] = math.cos(a)
            r[c + 1, k] = math.sin(a)
            r[c + 2, k] = math.cos(2.0 * a)
            r[c + 3, k] = math.sin(2.0 * a)
    return r


@njit(cache=True)
def _phasors(ph, dyn, a):
    """f1 e^(i theta_a) and f2 e^(2 i theta_a) (re, im each) at the anchor step a."""
    return _phasors_at(shaft_angle(ph, float(a)), dyn)


@njit(cache=True)
def _phasors_at(th, dyn):
    """f1 e^(i th) and f2 e^(2 i th) (re, im each)."""
    c, s = math.cos(th), math.sin(th)
    c2, s2 = c * c - s * s, 2.0 * c * s
    return (dyn.f1_re * c - dyn.f1_im * s, dyn.f1_re * s + dyn.f1_im * c,
            dyn.f2_re * c2 - dyn.f2_im * s2, dyn.f2_re * s2 + dyn.f2_im * c2)


@njit(cache=True, nogil=True)
def block_forces(ph, dyn, n_first, nb, rot, fb):
    """The shaft force at the start and the middle of steps n_first .. into fb[0], fb[1]:
    Re(f1 e^(i theta)) + Re(f2 e^(2 i theta)) with the phasors f1 e^(i theta_a),
    f2 e^(2 i theta_a) exact at every absolute multiple a of ANCHOR steps, turned by
    k omega_s dt (and its double) in between (a ramp's acceleration is neglected over 256
    steps: 9e-7 rad at 1000 rpm/s), so the values depend on the absolute step only; the
    loop over a run of steps of one anchor has no dependency between its steps."""
    b = 0
    while b < nb:
        n = n_first + b
        a = n - n % ANCHOR
        p1r, p1i, p2r, p2i = _phasors(ph, dyn, a)
        k0 = n - a
        run = min(ANCHOR - k0, nb - b)
        r0, r1, r2, r3 = rot[0], rot[1], rot[2], rot[3]
        r4, r5, r6, r7 = rot[4], rot[5], rot[6], rot[7]
        start, middle = fb[0], fb[1]
        for q in range(run):
            k = k0 + q
            start[b + q] = (p1r * r0[k] - p1i * r1[k]) + (p2r * r2[k] - p2i * r3[k])
            middle[b + q] = (p1r * r4[k] - p1i * r5[k]) + (p2r * r6[k] - p2i * r7[k])
        b += run


@njit(cache=True)
def anchored_force(shaft, dyn, rot, n, half, anchor):
    """The shaft force at step n (half = 0) or n + 1/2 (half = 1), the value block_forces
    gives the map steps, for the explicit steps between them; ``shaft`` the Phase's
    (th_ref, ws_dt, ws_acc, n_ref), not the Phase (its arrays would be counted a reference
    at each of an explicit step's three calls); ``anchor`` holds the last anchor step used
    and its phasors (anchor[0] = -1: none yet)."""
    a = n - n % ANCHOR
    if anchor[0] != a:
        th = shaft_angle_of(shaft[0], shaft[1], shaft[2], shaft[3], float(a))
        anchor[1], anchor[2], anchor[3], anchor[4] = _phasors_at(th, dyn)
        anchor[0] = a
    k, c = n - a, 4 * half
    return ((anchor[1] * rot[c, k] - anchor[2] * rot[c + 1, k])
            + (anchor[3] * rot[c + 2, k] - anchor[4] * rot[c + 3, k]))


@njit(cache=True, fastmath=FLAGS)
def map_run(y, i0, i1, n0, ph, dyn, tab, out, rot):
    """Steps n0 + i0 .. n0 + i1 - 1 (absolute) without impact force, each as its
    interpolated linear map: the hot loop of the fast path. Per block, a first pass finds
    every step's row j and weight w (independent, vectorizable); the vector block
    (simd.advance_block) then moves the state to M y + g, M and g interpolated between rows
    j and j + 1, and writes the outputs. A shaft force (forcing.*) enters as its value at the
    step's middle times the tabulated unit response (the RK4 stages would differ by
    O((omega_s dt)^2), 1e-9 of it at 2 MHz); ``rot`` the turns of its phasors
    (:func:`_rotations`, once per chunk). With a load that follows the shaft force
    (``dyn.share``, the load L = share x the force) the shaft keeps the rest of the force,
    and the shift of the approach, x_q(psi, F_r + L) - x_q(psi, F_r) (the shift table:
    :func:`turned_shifts`), times the step start's c1 acts between the rings (+ on the
    shaft, - on the housing): the linearised equilibrium moved to Eq. 22's under the
    turned load; the shifts of K_b and C_e times the rings' deflection from it and their
    relative velocity act so too, a rank-one change of the step's map applied to the state
    (simd.advance_block_loaded): the ball springs' stiffness under the turned load
    (docs/model.md)."""
    mp, n_map = tab.maps, tab.n_map
    scale = n_map / tab.spacing
    inv = 1.0 / n_map
    forced = dyn.forced != 0
    turning = dyn.share != 0.0
    sh, sc = tab.shift, shift_scales(tab.n_shift, tab.spacing, tab.load_step, tab.load_min)
    rows = np.empty(MAP_BLOCK, dtype=np.int64)
    weights = np.empty(MAP_BLOCK)
    angs = np.empty(MAP_BLOCK)
    ramp = np.arange(MAP_BLOCK).astype(np.float64)
    # the shaft force at the steps' start and at their middle
    fb = np.zeros((2, MAP_BLOCK))
    # turning (turned_shifts): the shifts at the multiples of SHIFT_EVERY from the one at or
    # before the block to the one at or after its end
    one_a, one_f = np.zeros(1), np.zeros((2, 1))
    sx = np.zeros((MAP_BLOCK // SHIFT_EVERY + 3 if turning else 1, 4))
    # the constants of the vector block; the last, the shaft's share of the shaft force
    # (1 - share), read by the loaded block only
    kc = np.array((dyn.static_s, dyn.static_h, dyn.ks, dyn.cs, dyn.kh, dyn.ch, dyn.inv_ms,
                   dyn.inv_mh, 1.0 - dyn.share))
    i = i0
    while i < i1:
        nb = min(MAP_BLOCK, i1 - i)
        block_angles(ph, n0 + i, nb, angs, ramp)
        for b in range(nb):
            u = angs[b] * scale
            u -= n_map * math.floor(u * inv)
            j = min(int(u), n_map - 1)
            rows[b] = j
            weights[b] = u - j
        if turning:
            block_forces(ph, dyn, n0 + i, nb, rot, fb)
            base = turned_shifts(ph, dyn, sh, sc, n0 + i, nb, angs, ramp, rot, one_a, one_f, sx,
                                 fb)
            advance_block_loaded(mp, rows, weights, nb, y, kc, out, i, tab.forced, fb,
                                 tab.between, sx, base)
        elif forced:
            block_forces(ph, dyn, n0 + i, nb, rot, fb)
            advance_block_forced(mp, rows, weights, nb, y, kc, out, i, tab.forced, fb)
        else:
            advance_block(mp, rows, weights, nb, y, kc, out, i, tab.forced, fb)
        i += nb


@njit(cache=True, nogil=True)
def turned_shifts(ph, dyn, sh, sc, n_first, nb, angs, ramp, rot, one_a, one_f, sx, fb):
    """The shifts the loaded vector block (simd.advance_block_loaded) reads for a block of
    map steps n_first .. n_first + nb - 1 under a load that follows the shaft force (map_run;
    ``angs`` their cage angles, fb[0] the shaft force at their start): sx[m] the shifts of
    x_q, K_b, C_e (and 0) from the shift table at the absolute step s0 + m SHIFT_EVERY, s0
    the multiple at or before the block, up to the one at or after its end (their angle and
    force as a block computes them wherever they fall: any chunking gives the same values),
    each row read as one 4-vector (simd.shift_row: shift_at's bits, 5 against 13 ns a map
    step for the scalar lookups, docs/benchmarks.md). Returns n_first - s0: the block
    interpolates each step's shifts linearly between those rows (and the middle's at half
    a step further)."""
    share = dyn.share
    one = np.int64(1)  # not the literal 1: the callees compiled once, for any count
    s0 = n_first - n_first % SHIFT_EVERY
    last = n_first + nb
    e0 = last + (-last) % SHIFT_EVERY
    for m in range((e0 - s0) // SHIFT_EVERY + 1):
        n = s0 + m * SHIFT_EVERY
        b = n - n_first
        if 0 <= b < nb:
            psi, force = angs[b], fb[0, b]
        else:  # before or after the block: the same values a block there gives
            block_angles(ph, n, one, one_a, ramp)
            block_forces(ph, dyn, n, one, rot, one_f)
            psi, force = one_a[0], one_f[0, 0]
        j, w, c, wa, wb, wc, wd = shift_weights(sh, sc, psi, share * force)
        shift_row(sh, j, c, w, wa, wb, wc, wd, sx, m)
    return n_first - s0


@njit(cache=True)
def stage_coefficients(psi, t, table, n_grid, scale, inv, w_t0, w_t1, w_tab, w0):
    """c0, c1, c2, N_LZ at a stage of an explicit step: from the phase table (``scale`` =
    n_grid / spacing, ``inv`` = 1 / n_grid: interpolate_scaled), or from the window's table
    when a moving defect holds a ball at time t; the window pointer, and the window (-1:
    none)."""
    w, w0 = window_at(t, w_t0, w_t1, w0)
    if w >= 0:
        c0, c1, c2, nlz = window_row(t, w_t0, w_t1, w_tab, w)
        return c0, c1, c2, nlz, w0, w
    c0, c1, c2, nlz = interpolate_scaled(table, n_grid, scale, inv, psi, np.int64(0))
    return c0, c1, c2, nlz, w0, w


@njit(cache=True, nogil=True)
def integrate_map(state, n0, n_steps, ph, dyn, tab, brg, ev, out):
    """The fast path: runs of steps outside the events ``ev`` (Events: impact pulses and
    the windows of moving defects, merged into ``ev.busy``) go through :func:`map_run`; a
    step that overlaps one is integrated explicitly (coefficients from the phase table, or
    from the window's table inside a window; the pulse and shaft force at the stage times).
    ``brg`` is unused here (the windows' tables are filled before).
    Same state and outputs as :func:`.rk4.integrate_explicit`. Whether a step is explicit
    depends on its absolute time only, so any chunking gives the same samples.
    The tuples' arrays are taken out once: numba counts a reference at every read of a
    tuple's array field, which made each explicit step cost ten times its arithmetic."""
    dt = ph.dt
    half = 0.5 * dt
    i_t0, i_dur, i_peak = ev.pulses.t0, ev.pulses.duration, ev.pulses.peak
    w_t0, w_t1, w_tab = ev.windows.t0, ev.windows.t1, ev.windows.table
    table, n_grid, maps, n_map, spacing = tab.table, tab.n_grid, tab.maps, tab.n_map, tab.spacing
    o_as, o_ah, o_nlz, full = out.a_s, out.a_h, out.n_lz, out.full
    o_xs, o_vs, o_xh, o_vh, o_ce = out.xs, out.vs, out.xh, out.vh, out.ce
    w_dt = ph.w_dt
    psi_ref, n_ref, w_acc, slip, u_ref = ph.psi_ref, ph.n_ref, ph.w_acc, ph.slip, ph.u_ref
    k_steps, knot0, cum, xi = ph.knot_steps, ph.knot0, ph.cum, ph.xi
    p_t0, p_dur = ev.busy.t0, ev.busy.duration
    n_p = p_t0.shape[0]
    forced = dyn.forced != 0
    turning = dyn.share != 0.0
    share, keep = dyn.share, 1.0 - dyn.share
    sh, sc = tab.shift, shift_scales(tab.n_shift, spacing, tab.load_step, tab.load_min)
    srow = np.zeros((1, 4))  # shift_at's scratch row
    rot = _rotations(ph.ws_dt) if forced else np.zeros((8, 1))
    anchor = np.full(5, -1.0)  # the explicit steps' shaft force (anchored_force)
    shaft = (ph.th_ref, ph.ws_dt, ph.ws_acc, ph.n_ref)
    # the tables' quotients of interpolate, once (interpolate_scaled)
    grid_scale, grid_inv = n_grid / spacing, 1.0 / n_grid
    map_scale, map_inv = n_map / spacing, 1.0 / n_map
    w0 = np.int64(0)
    p = 0
    pf = np.int64(0)  # first impact pulse not yet over
    p_seen, first = -1, 0  # the event whose last step before it is ``first``
    # int64 values, not literals: each callee compiled once (numba compiles a literal's
    # own specialisation), here and in map_run
    i, start, middle = np.int64(0), np.int64(0), np.int64(1)
    while i < n_steps:
        while p < n_p and (n0 + i) * dt > p_t0[p] + p_dur[p]:
            p += 1
        # the first step from i whose end reaches the next event
        stop = n_steps
        if p < n_p:
            if p != p_seen:  # once per event (i only grows: a later i gives the same stop)
                p_seen = p
                first = int(math.floor(p_t0[p] / dt)) - n0 - 1
                while first + 1 < n_steps and (n0 + first + 1) * dt < p_t0[p]:
                    first += 1
                while first >= i and (n0 + first + 1) * dt >= p_t0[p]:
                    first -= 1
            stop = min(n_steps, max(i, first + 1))
        if stop > i:
            map_run(state, i, stop, n0, ph, dyn, tab, out, rot)
            i = stop
            continue
        # step i overlaps an event: explicit RK4
        xs, vs, xh, vh = state[0], state[1], state[2], state[3]
        t = (n0 + i) * dt
        t_next = (n0 + i + 1) * dt
        psi = cage_angle_of(psi_ref, w_dt, n_ref, w_acc, slip, u_ref, k_steps, knot0, cum, xi,
                            n0 + i)
        f1, pf = pulse_at(t, pf, i_t0, i_dur, i_peak)
        w, w0 = window_at(t, w_t0, w_t1, w0)
        fs1, fsm, fse = 0.0, 0.0, 0.0
        if forced:
            fs1 = anchored_force(shaft, dyn, rot, n0 + i, start, anchor)
            fsm = anchored_force(shaft, dyn, rot, n0 + i, middle, anchor)
            fse = anchored_force(shaft, dyn, rot, n0 + i + 1, start, anchor)
        if w >= 0:  # a window's table is solved under the turned load (fill_window_tables)
            a0, a1, a2, nlz1 = window_row(t, w_t0, w_t1, w_tab, w)
        else:  # the step start's coefficients are columns 20-23 of the map table
            a0, a1, a2, nlz1 = interpolate_scaled(maps, n_map, map_scale, map_inv, psi,
                                                  np.int64(20))
            if turning:
                d0, d1, d2 = shift_at(sh, sc, psi, share * fs1, srow)
                a0 += d0
                a1 += d1
                a2 += d2
        r1 = equations.rows(dyn, a0, a1, a2, f1, fs1 * keep)
        a1s, a1h = equations.accel(r1, xs, vs, xh, vh)
        o_as[i] = a1s
        o_ah[i] = a1h
        o_nlz[i] = nlz1
        if full:
            o_xs[i] = xs
            o_vs[i] = vs
            o_xh[i] = xh
            o_vh[i] = vh
            o_ce[i] = a2
        cm0, cm1, cm2, _, w0, wm = stage_coefficients(psi + 0.5 * w_dt, t + half, table,
                                                      n_grid, grid_scale, grid_inv, w_t0,
                                                      w_t1, w_tab, w0)
        ce0, ce1, ce2, _, w0, we = stage_coefficients(psi + w_dt, t_next, table, n_grid,
                                                      grid_scale, grid_inv, w_t0, w_t1, w_tab,
                                                      w0)
        if turning:  # outside a window: the coefficients under the turned load
            if wm < 0:
                d0, d1, d2 = shift_at(sh, sc, psi + 0.5 * w_dt, share * fsm, srow)
                cm0 += d0
                cm1 += d1
                cm2 += d2
            if we < 0:
                d0, d1, d2 = shift_at(sh, sc, psi + w_dt, share * fse, srow)
                ce0 += d0
                ce1 += d1
                ce2 += d2
        fm, pf = pulse_at(t + half, pf, i_t0, i_dur, i_peak)
        fe, pf = pulse_at(t_next, pf, i_t0, i_dur, i_peak)
        xs, vs, xh, vh = step_linear(
            xs, vs, xh, vh, r1,
            equations.rows(dyn, cm0, cm1, cm2, fm, fsm * keep),
            equations.rows(dyn, ce0, ce1, ce2, fe, fse * keep),
            dt)
        state[0], state[1], state[2], state[3] = xs, vs, xh, vh
        i += 1
