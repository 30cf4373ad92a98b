"""Compiled (numba) kernels: quasi-static load distribution and the RK4 integrator.

Imports numpy and numba only. Everything arrives as plain floats and arrays in SI
units (m, N, s, rad); :mod:`.model` derives them from the parameters.

The integrated equations (Eq. 30, as read in docs/model.md) with x = x_s - x_h:

    f     = F_r + K_b(t) (x - x_q(t))              bearing force on the housing
    m_s a_s = -c_s v_s - C_e(t)(v_s - v_h) - k_s x_s - f
    m_h a_h = -c_h v_h + C_e(t)(v_s - v_h) + f - F_r + F_imp(t)

where x_q, K_b = sum K_i cos^2 psi_i (Eq. 19) and C_e = sum c_e,i cos^2 psi_i
(Eq. 32) come from the quasi-static solution of Eq. 22 at the cage angle.
"""

from __future__ import annotations

import math
import types
from typing import NamedTuple

import numpy as np
from numba import njit

from .defect import sink_depth


class KernelConstants(NamedTuple):
    """Plain constants of the compiled model (SI units)."""

    n_balls: int
    spacing: float          # phi_s = 2 pi / Z (rad)
    radial_load: float      # F_r (N)
    kn: float               # K_n of a ball on both raceways (N/m^1.5)
    kn_defect: float        # K_n of a ball whose outer contact is the defect edge
    offset: float           # p_d/2 + film thickness (m), Eq. 21
    damping_coef: float     # C of c_e,ball = C F^p (N s/m / N^p), Eq. 32-33
    damping_exp: float      # p
    defect_on: int          # 1 when the defect is modelled
    defect_entry: float     # psi_l = alpha - theta_d / 2 (rad)
    theta_d: float          # angular span of the defect (rad)
    sink_st: float          # sqrt(rf) * T of Eq. 29, <= 0 for an unloaded ball
    sink_ratio: float       # (R_o + r_d)/(R_b + r_d), Eq. 24
    sink_radius: float      # R_b + r_d, Eq. 23


class Structure(NamedTuple):
    """Lumped shaft and housing (Fig. 7b); the housing carries the dead load F_r."""

    inv_ms: float   # 1 / m_s (1/kg): the kernels multiply, never divide
    inv_mh: float
    ks: float
    cs: float
    ch: float
    fr: float


TWO_PI = 2.0 * math.pi


@njit(cache=True)
def solve_approach(cosv, offv, knv, n, fr, x_guess):
    """Solve Eq. 22 for the relative approach x (m) of the rings.

    sum_i K_n,i [x cos psi_i - o_i]_+^1.5 cos psi_i = F_r, for the n balls given
    by their cos psi_i, offsets o_i = p_d/2 + h_s,i + h_min (Eq. 21) and K_n,i.
    The left side is convex and increasing in x, so Newton's method started on
    the right of the root decreases monotonically to it; the start is the warm
    guess if it lies right of the root, else an upper bound from the most
    favourably placed ball carrying the whole load.
    """
    best = -1
    for i in range(n):
        if cosv[i] > 0.0 and (best < 0 or cosv[i] > cosv[best]):
            best = i
    c = cosv[best]
    x_hi = (offv[best] + (fr / (knv[best] * c)) ** (2.0 / 3.0)) / c
    x = x_hi
    if x_guess > 0.0 and x_guess < x_hi:
        g = -fr
        for i in range(n):
            d = x_guess * cosv[i] - offv[i]
            if cosv[i] > 0.0 and d > 0.0:
                g += knv[i] * d * math.sqrt(d) * cosv[i]
        if g >= 0.0:
            x = x_guess
    for _ in range(200):
        g = -fr
        dg = 0.0
        for i in range(n):
            d = x * cosv[i] - offv[i]
            if cosv[i] > 0.0 and d > 0.0:
                sq = math.sqrt(d)
                g += knv[i] * d * sq * cosv[i]
                dg += 1.5 * knv[i] * sq * cosv[i] * cosv[i]
        step = g / dg
        x_new = x - step
        if not (step > 1e-14 * x):
            if x_new > 0.0 and step > 0.0:
                x = x_new
            break
        x = x_new
    return x


@njit(cache=True)
def quasi_static(psi, k, x_guess, cosv, offv, knv):
    """Quasi-static state at cage angle ``psi`` (rad, ball 1 from the load line).

    Returns (x_q (m), K_b (N/m), C_e (N s/m), N_LZ, h_s (m) and F (N) of the ball
    in the defect, index of that ball or -1). Ball i (0-based) sits at
    psi + i phi_s (Sec. 3.1: ball 1 moves towards ball 2's place).
    """
    n = k.n_balls
    in_defect = -1
    hs = 0.0
    for i in range(n):
        ang = psi + i * k.spacing
        cosv[i] = math.cos(ang)
        offv[i] = k.offset
        knv[i] = k.kn
        if k.defect_on == 1:
            rel = (ang - k.defect_entry) % TWO_PI
            if rel < k.theta_d:
                in_defect = i
                hs = sink_depth(rel, k.theta_d, k.sink_st, k.sink_ratio, k.sink_radius)
                offv[i] = k.offset + hs
                knv[i] = k.kn_defect
    x = solve_approach(cosv, offv, knv, n, k.radial_load, x_guess)
    kb = 0.0
    ce = 0.0
    nlz = 0
    f_def = 0.0
    for i in range(n):
        d = x * cosv[i] - offv[i]
        if cosv[i] > 0.0 and d > 0.0:
            sq = math.sqrt(d)
            f = knv[i] * d * sq
            c2 = cosv[i] * cosv[i]
            kb += 1.5 * knv[i] * sq * c2
            ce += k.damping_coef * f ** k.damping_exp * c2
            nlz += 1
            if i == in_defect:
                f_def = f
    return x, kb, ce, nlz, hs, f_def, in_defect


@njit(cache=True)
def ball_loads(psi, k, cosv, offv, knv, out_force):
    """Per-ball contact force (N) at cage angle ``psi`` into ``out_force``; returns x."""
    x, kb, ce, nlz, hs, f_def, idx = quasi_static(psi, k, -1.0, cosv, offv, knv)
    for i in range(k.n_balls):
        d = x * cosv[i] - offv[i]
        out_force[i] = knv[i] * d * math.sqrt(d) if (cosv[i] > 0.0 and d > 0.0) else 0.0
    return x


@njit(cache=True)
def build_table(k, n_grid, table):
    """Quasi-static x_q, K_b, C_e, N_LZ in the rows of ``table`` (n_grid + 1, 4) on a
    uniform grid of cage phases over one ball spacing [0, phi_s]: at steady
    conditions the solution repeats with phi_s."""
    n = k.n_balls
    cosv = np.empty(n)
    offv = np.empty(n)
    knv = np.empty(n)
    h = k.spacing / n_grid
    x = -1.0
    for j in range(n_grid + 1):
        x, kb, ce, nlz, hs, fd, idx = quasi_static(j * h, k, x, cosv, offv, knv)
        table[j, 0] = x
        table[j, 1] = kb
        table[j, 2] = ce
        table[j, 3] = nlz


@njit(cache=True)
def _rows(xq, kb, ce, fimp, st):
    """The equations of motion as a_s = s . y + s0, a_h = h . y + h0, y = (x_s, v_s, x_h, v_h).

    The rows depend on the coefficients only, so they are computed off the
    integrator's critical path; the RK4 stages are then short dot products.
    """
    ims, imh = st.inv_ms, st.inv_mh
    s1 = -(st.ks + kb) * ims
    s2 = -(st.cs + ce) * ims
    s3 = kb * ims
    s4 = ce * ims
    s0 = (kb * xq - st.fr) * ims
    h1 = kb * imh
    h2 = ce * imh
    h3 = -kb * imh
    h4 = -(st.ch + ce) * imh
    h0 = (fimp - kb * xq) * imh
    return s0, s1, s2, s3, s4, h0, h1, h2, h3, h4


@njit(cache=True)
def _accel(r, xs, vs, xh, vh):
    a_s = (r[1] * xs + r[2] * vs) + (r[3] * xh + r[4] * vh) + r[0]
    a_h = (r[6] * xs + r[7] * vs) + (r[8] * xh + r[9] * vh) + r[5]
    return a_s, a_h


@njit(cache=True)
def _pulse(t, p, p_t0, p_dur, p_peak):
    """Half-sine impact force (N) at time t; p is the first pulse not yet over."""
    n = p_t0.shape[0]
    if p >= n or t < p_t0[p]:
        return 0.0, p
    while p < n and t > p_t0[p] + p_dur[p]:
        p += 1
    if p < n and t >= p_t0[p]:
        return p_peak[p] * math.sin(math.pi * (t - p_t0[p]) / p_dur[p]), p
    return 0.0, p


@njit(cache=True)
def table_coefficients(psi, table, n_grid, k, x_guess, cosv, offv, knv):
    """x_q, K_b, C_e (linear interpolation) and N_LZ (nearest) from the phase table."""
    u = psi * (n_grid / k.spacing)
    u -= n_grid * math.floor(u * (1.0 / n_grid))
    j = int(u)
    if j >= n_grid:  # u rounded up to n_grid
        j = n_grid - 1
    elif j < 0:
        j = 0
    w = u - j
    a = table[j]
    b = table[j + 1]
    xq = a[0] + w * (b[0] - a[0])
    kb = a[1] + w * (b[1] - a[1])
    ce = a[2] + w * (b[2] - a[2])
    nlz = a[3] if w < 0.5 else b[3]
    return xq, kb, ce, np.int64(nlz)


@njit(cache=True)
def direct_coefficients(psi, table, n_grid, k, x_guess, cosv, offv, knv):
    """x_q, K_b, C_e and N_LZ from solving Eq. 22 at psi (the reference path)."""
    xq, kb, ce, nlz, hs, fd, idx = quasi_static(psi, k, x_guess, cosv, offv, knv)
    return xq, kb, ce, np.int64(nlz)


@njit(cache=True)
def _rk4_linear(xs, vs, xh, vh, r1, rm, re, dt):
    """One classical RK4 step of the linear equations with rows r1 (t), rm (t + dt/2), re
    (t + dt); returns the next (x_s, v_s, x_h, v_h)."""
    half = 0.5 * dt
    a1s, a1h = _accel(r1, xs, vs, xh, vh)
    x2s = xs + half * vs
    v2s = vs + half * a1s
    x2h = xh + half * vh
    v2h = vh + half * a1h
    a2s, a2h = _accel(rm, x2s, v2s, x2h, v2h)
    x3s = xs + half * v2s
    v3s = vs + half * a2s
    x3h = xh + half * v2h
    v3h = vh + half * a2h
    a3s, a3h = _accel(rm, x3s, v3s, x3h, v3h)
    x4s = xs + dt * v3s
    v4s = vs + dt * a3s
    x4h = xh + dt * v3h
    v4h = vh + dt * a3h
    a4s, a4h = _accel(re, x4s, v4s, x4h, v4h)
    sixth = dt / 6.0
    return (xs + sixth * (vs + 2.0 * v2s + 2.0 * v3s + v4s),
            vs + sixth * (a1s + 2.0 * a2s + 2.0 * a3s + a4s),
            xh + sixth * (vh + 2.0 * v2h + 2.0 * v3h + v4h),
            vh + sixth * (a1h + 2.0 * a2h + 2.0 * a3h + a4h))


BLOCK = 2048  # steps per block: coefficients of a block are filled before it is integrated


def _integrate(state, n0, n_steps, dt, n_ref, psi_ref, omega_c, st, k,
               table, n_grid, p_t0, p_dur, p_peak, full,
               out_xs, out_vs, out_xh, out_vh, out_as, out_ah, out_nlz, out_ce):
    """Advance ``state`` = [x_s, v_s, x_h, v_h, x_q guess] by n_steps RK4 steps of dt.

    Step n (absolute index) starts at t = n dt with cage angle
    psi_ref + omega_c dt (n - n_ref). Row i of the outputs is the state, the
    acceleration and the quasi-static N_LZ, C_e at the start of step n0 + i;
    displacements, velocities and C_e are written only when ``full``.

    The global ``coefficients`` is :func:`table_coefficients` in
    :func:`integrate_table` and :func:`direct_coefficients` (Eq. 22 solved at every
    stage time) in :func:`integrate_direct`: one source, two compiled loops. The
    coefficients of a block of steps (at every half step) are evaluated first, so
    that the latency-bound RK4 recurrence runs apart from the lookups.
    """
    n = k.n_balls
    cosv = np.empty(n)
    offv = np.empty(n)
    knv = np.empty(n)
    cx = np.empty(2 * BLOCK + 1)
    ckb = np.empty(2 * BLOCK + 1)
    cce = np.empty(2 * BLOCK + 1)
    cnlz = np.empty(2 * BLOCK + 1, dtype=np.int64)
    xs, vs, xh, vh, xg = state[0], state[1], state[2], state[3], state[4]
    half_w = 0.5 * omega_c * dt
    half = 0.5 * dt
    p = 0
    base = 2 * (n0 - n_ref)  # half steps since the reference
    done = 0
    while done < n_steps:
        nb = min(BLOCK, n_steps - done)
        for j in range(2 * nb + 1):
            psi = psi_ref + half_w * (base + 2 * done + j)
            xq, kb, ce, nlz = coefficients(psi, table, n_grid, k, xg, cosv, offv, knv)
            xg = xq
            cx[j] = xq
            ckb[j] = kb
            cce[j] = ce
            cnlz[j] = nlz
        t_blk = (n0 + done) * dt
        f1, p = _pulse(t_blk, p, p_t0, p_dur, p_peak)
        r1 = _rows(cx[0], ckb[0], cce[0], f1, st)
        for b in range(nb):
            i = done + b
            t = (n0 + i) * dt
            a1s, a1h = _accel(r1, xs, vs, xh, vh)
            out_as[i] = a1s
            out_ah[i] = a1h
            out_nlz[i] = cnlz[2 * b]
            if full:
                out_xs[i] = xs
                out_vs[i] = vs
                out_xh[i] = xh
                out_vh[i] = vh
                out_ce[i] = cce[2 * b]
            fm, p = _pulse(t + half, p, p_t0, p_dur, p_peak)
            rm = _rows(cx[2 * b + 1], ckb[2 * b + 1], cce[2 * b + 1], fm, st)
            fe, p = _pulse((n0 + i + 1) * dt, p, p_t0, p_dur, p_peak)  # = next step's t
            re = _rows(cx[2 * b + 2], ckb[2 * b + 2], cce[2 * b + 2], fe, st)
            xs, vs, xh, vh = _rk4_linear(xs, vs, xh, vh, r1, rm, re, dt)
            r1 = re  # the next step's first stage
        done += nb
    state[0] = xs
    state[1] = vs
    state[2] = xh
    state[3] = vh
    state[4] = xg


def _specialize(name: str, coefficients_fn):
    """Compile ``_integrate`` with ``coefficients`` bound to ``coefficients_fn``.

    A separate function object per binding keeps numba's on-disk cache valid
    (a function passed as an argument would be recompiled in every process).
    """
    g = dict(globals())
    g["coefficients"] = coefficients_fn
    fn = types.FunctionType(_integrate.__code__, g, name, _integrate.__defaults__)
    fn.__qualname__ = name
    fn.__doc__ = _integrate.__doc__
    fn.__module__ = __name__
    return njit(cache=True)(fn)


integrate_direct = _specialize("integrate_direct", direct_coefficients)
#: the explicit loop with table coefficients, kept as the reference of the map path
integrate_table = _specialize("integrate_table", table_coefficients)

#: columns of a map-table row: M (4x4, row major), g (4), x_q, K_b, C_e, N_LZ at the step start
MAP_COLUMNS = 24


@njit(cache=True)
def _unforced(r):
    return (0.0, r[1], r[2], r[3], r[4], 0.0, r[6], r[7], r[8], r[9])


@njit(cache=True)
def build_map(k, st, table, n_grid, n_map, omega_dt, dt, out):
    """Rows (n_map + 1, MAP_COLUMNS): for a step starting at cage phase j phi_s / n_map,
    the RK4 step as a linear map y_next = M y + g (the equations are linear in the state
    once the coefficients are known; M, g are the RK4 step applied to the unit vectors
    and to zero), and x_q, K_b, C_e, N_LZ at the step start. Without impact force: steps
    with a pulse are integrated explicitly."""
    dummy = np.empty(1)
    for j in range(n_map + 1):
        psi = j * k.spacing / n_map
        c1 = table_coefficients(psi, table, n_grid, k, 0.0, dummy, dummy, dummy)
        cm = table_coefficients(psi + 0.5 * omega_dt, table, n_grid, k, 0.0, dummy, dummy, dummy)
        ce = table_coefficients(psi + omega_dt, table, n_grid, k, 0.0, dummy, dummy, dummy)
        r1 = _rows(c1[0], c1[1], c1[2], 0.0, st)
        rm = _rows(cm[0], cm[1], cm[2], 0.0, st)
        re = _rows(ce[0], ce[1], ce[2], 0.0, st)
        g = _rk4_linear(0.0, 0.0, 0.0, 0.0, r1, rm, re, dt)
        u1, um, ue = _unforced(r1), _unforced(rm), _unforced(re)
        for i in range(4):
            e = _rk4_linear(1.0 if i == 0 else 0.0, 1.0 if i == 1 else 0.0,
                            1.0 if i == 2 else 0.0, 1.0 if i == 3 else 0.0, u1, um, ue, dt)
            for r in range(4):
                out[j, 4 * r + i] = e[r]
        for r in range(4):
            out[j, 16 + r] = g[r]
        out[j, 20] = c1[0]
        out[j, 21] = c1[1]
        out[j, 22] = c1[2]
        out[j, 23] = c1[3]


MAP_BLOCK = 1024  # steps whose maps are interpolated together before they are applied


@njit(cache=True, fastmath=True)
def _map_run(y, i0, i1, m0, psi_ref, wdt, k, st, mp, n_map, full,
             out_xs, out_vs, out_xh, out_vh, out_as, out_ah, out_nlz, out_ce):
    """Steps i0..i1-1 (m0 + i steps after the reference) without impact force, each as
    its interpolated linear map: the hot loop of the table path. Per block, a first pass
    interpolates every step's row (independent, vectorizable), a second applies them
    (the recurrence: one 4x4 product per step)."""
    xs, vs, xh, vh = y[0], y[1], y[2], y[3]
    scale = n_map / k.spacing
    inv = 1.0 / n_map
    ims, imh = st.inv_ms, st.inv_mh
    buf = np.empty((MAP_BLOCK, MAP_COLUMNS))
    nlz = np.empty(MAP_BLOCK, dtype=np.int8)
    i = i0
    while i < i1:
        nb = min(MAP_BLOCK, i1 - i)
        for b in range(nb):
            u = (psi_ref + wdt * (m0 + i + b)) * scale
            u -= n_map * math.floor(u * inv)
            j = min(int(u), n_map - 1)
            w = u - j
            lo = mp[j]
            hi = mp[j + 1]
            row = buf[b]
            for q in range(MAP_COLUMNS):
                row[q] = lo[q] + w * (hi[q] - lo[q])
            nlz[b] = lo[23] if w < 0.5 else hi[23]
        for b in range(nb):
            mv = buf[b]
            f = st.fr + mv[21] * ((xs - xh) - mv[20])
            rv = vs - vh
            out_as[i + b] = (-st.cs * vs - mv[22] * rv - st.ks * xs - f) * ims
            out_ah[i + b] = (-st.ch * vh + mv[22] * rv + f - st.fr) * imh
            out_nlz[i + b] = nlz[b]
            if full:
                out_xs[i + b] = xs
                out_vs[i + b] = vs
                out_xh[i + b] = xh
                out_vh[i + b] = vh
                out_ce[i + b] = mv[22]
            nxs = (mv[0] * xs + mv[1] * vs) + (mv[2] * xh + mv[3] * vh) + mv[16]
            nvs = (mv[4] * xs + mv[5] * vs) + (mv[6] * xh + mv[7] * vh) + mv[17]
            nxh = (mv[8] * xs + mv[9] * vs) + (mv[10] * xh + mv[11] * vh) + mv[18]
            nvh = (mv[12] * xs + mv[13] * vs) + (mv[14] * xh + mv[15] * vh) + mv[19]
            xs, vs, xh, vh = nxs, nvs, nxh, nvh
        i += nb
    y[0], y[1], y[2], y[3] = xs, vs, xh, vh


@njit(cache=True)
def integrate_map(state, n0, n_steps, dt, n_ref, psi_ref, omega_c, st, k,
                  table, n_grid, mp, n_map, p_t0, p_dur, p_peak, full,
                  out_xs, out_vs, out_xh, out_vh, out_as, out_ah, out_nlz, out_ce):
    """The table path: runs of steps without impact force go through :func:`_map_run`;
    a step during an impact pulse is integrated explicitly (coefficients from ``table``,
    the pulse at the stage times). Same arguments and outputs as :func:`_integrate`.
    Whether a step is explicit depends on its absolute time only, so any chunking gives
    the same samples."""
    wdt = omega_c * dt
    half = 0.5 * dt
    scale = n_map / k.spacing
    inv = 1.0 / n_map
    dummy = np.empty(1)
    n_p = p_t0.shape[0]
    m0 = n0 - n_ref
    p = 0
    i = 0
    while i < n_steps:
        while p < n_p and (n0 + i) * dt > p_t0[p] + p_dur[p]:
            p += 1
        # the first step from i whose end reaches the next pulse
        stop = n_steps
        if p < n_p:
            first = int(math.floor(p_t0[p] / dt)) - n0 - 1
            while first + 1 < n_steps and (n0 + first + 1) * dt < p_t0[p]:
                first += 1
            while first >= i and (n0 + first + 1) * dt >= p_t0[p]:
                first -= 1
            stop = min(n_steps, max(i, first + 1))
        if stop > i:
            _map_run(state, i, stop, m0, psi_ref, wdt, k, st, mp, n_map, full,
                     out_xs, out_vs, out_xh, out_vh, out_as, out_ah, out_nlz, out_ce)
            i = stop
            continue
        # step i overlaps a pulse: explicit RK4
        xs, vs, xh, vh = state[0], state[1], state[2], state[3]
        t = (n0 + i) * dt
        t_next = (n0 + i + 1) * dt
        psi = psi_ref + wdt * (m0 + i)
        u = psi * scale
        u -= n_map * math.floor(u * inv)
        j = min(int(u), n_map - 1)
        w = u - j
        a = mp[j]
        b = mp[j + 1]
        f1, p = _pulse(t, p, p_t0, p_dur, p_peak)
        r1 = _rows(a[20] + w * (b[20] - a[20]), a[21] + w * (b[21] - a[21]),
                   a[22] + w * (b[22] - a[22]), f1, st)
        a1s, a1h = _accel(r1, xs, vs, xh, vh)
        out_as[i] = a1s
        out_ah[i] = a1h
        out_nlz[i] = a[23] if w < 0.5 else b[23]
        if full:
            out_xs[i] = xs
            out_vs[i] = vs
            out_xh[i] = xh
            out_vh[i] = vh
            out_ce[i] = a[22] + w * (b[22] - a[22])
        cm = table_coefficients(psi + 0.5 * wdt, table, n_grid, k, 0.0, dummy, dummy, dummy)
        ce = table_coefficients(psi + wdt, table, n_grid, k, 0.0, dummy, dummy, dummy)
        fm, p = _pulse(t + half, p, p_t0, p_dur, p_peak)
        fe, p = _pulse(t_next, p, p_t0, p_dur, p_peak)
        xs, vs, xh, vh = _rk4_linear(xs, vs, xh, vh, r1, _rows(cm[0], cm[1], cm[2], fm, st),
                                     _rows(ce[0], ce[1], ce[2], fe, st), dt)
        state[0], state[1], state[2], state[3] = xs, vs, xh, vh
        i += 1
