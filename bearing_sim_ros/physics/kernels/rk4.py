"""Classical RK4 of the equations of motion (kernels/equations.py).

The formulation's coefficients c0, c1, c2 (x_q, K_b, C_e in the physical ones) come from the
quasi-static solve at the stage times (t, t + dt/2, t + dt), as Fig. 8's per-step algorithm
does: solved directly (Eq. 22 at every stage, the reference path) or interpolated from the
phase table. Impact force
pulses are half sines evaluated at the stage times.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..schedule import half_step_angle
from . import equations
from .quasi_static import (
    coefficients_at,
    interpolate,
    shaft_force,
    shift_at,
    shift_scales,
    window_at,
    window_coefficients,
    window_row,
)

#: steps per block: the coefficients of a block are filled before it is integrated
BLOCK = 2048


@njit(cache=True)
def pulse_at(t, p, p_t0, p_dur, p_peak):
    """Half-sine impact force (N) at time t of the pulses starting at p_t0 (duration p_dur,
    peak p_peak: a Pulses' arrays, out of the tuple once per loop); p is the first pulse not
    yet over."""
    n = p_t0.shape[0]
    if p >= n or t < p_t0[p]:
        return 0.0, p
    while p < n and t > p_t0[p] + p_dur[p]:
        p += 1
    if p < n and t >= p_t0[p]:
        return p_peak[p] * math.sin(math.pi * (t - p_t0[p]) / p_dur[p]), p
    return 0.0, p


@njit(cache=True)
def step_linear(xs, vs, xh, vh, r1, rm, re, dt):
    """One classical RK4 step of the linear equations with rows r1 (t), rm (t + dt/2), re
    (t + dt); returns the next (x_s, v_s, x_h, v_h)."""
    accel = equations.accel
    half = 0.5 * dt
    a1s, a1h = accel(r1, xs, vs, xh, vh)
    x2s = xs + half * vs
    v2s = vs + half * a1s
    x2h = xh + half * vh
    v2h = vh + half * a1h
    a2s, a2h = accel(rm, x2s, v2s, x2h, v2h)
    x3s = xs + half * v2s
    v3s = vs + half * a2s
    x3h = xh + half * v2h
    v3h = vh + half * a2h
    a3s, a3h = accel(rm, x3s, v3s, x3h, v3h)
    x4s = xs + dt * v3s
    v4s = vs + dt * a3s
    x4h = xh + dt * v3h
    v4h = vh + dt * a3h
    a4s, a4h = accel(re, x4s, v4s, x4h, v4h)
    sixth = dt / 6.0
    return (xs + sixth * (vs + 2.0 * v2s + 2.0 * v3s + v4s),
            vs + sixth * (a1s + 2.0 * a2s + 2.0 * a3s + a4s),
            xh + sixth * (vh + 2.0 * v2h + 2.0 * v3h + v4h),
            vh + sixth * (a1h + 2.0 * a2h + 2.0 * a3h + a4h))


@njit(cache=True, nogil=True)
def integrate_explicit(state, n0, n_steps, ph, dyn, brg, tab, ev, out, direct):
    """Advance ``state`` = [x_s, v_s, x_h, v_h, x_q guess] by n_steps explicit RK4 steps.

    Step n (absolute index) starts at t = n dt with the cage angle of ``ph``. Row i of
    the outputs is the state, the acceleration and the quasi-static N_LZ, C_e at the
    start of step n0 + i. The coefficients come from Eq. 22 solved at every stage time
    when ``direct`` (the reference path; ``tab`` unused), else from the phase table. They
    are evaluated for a block of steps first, so that the latency-bound RK4 recurrence
    runs apart from the lookups. Inside a moving defect's window (``ev.windows``) Eq. 22 is
    solved with its sink (direct) or read from the window's table; ``ev.pulses`` are the
    impact forces and the shaft force (forcing.*) enters at the stage times. With a load
    that follows the shaft force (``dyn.share``) Eq. 22 is solved under F_r + share x the
    force (direct), or the phase table's x_q and K_b moved by the shift table to their
    values under it, and the shaft carries the rest of the force (docs/model.md, the load
    that turns).
    """
    win = ev.windows
    i_t0, i_dur, i_peak = ev.pulses.t0, ev.pulses.duration, ev.pulses.peak  # out once
    w_t0, w_t1, w_tab = win.t0, win.t1, win.table  # (kernels/linear_map.integrate_map)
    table, n_grid, spacing = tab.table, tab.n_grid, tab.spacing
    o_as, o_ah, o_nlz, full = out.a_s, out.a_h, out.n_lz, out.full
    o_xs, o_vs, o_xh, o_vh, o_ce = out.xs, out.vs, out.xh, out.vh, out.ce
    w0 = np.int64(0)
    has_windows = w_t0.shape[0] > 0
    forced = dyn.forced != 0
    turning = dyn.share != 0.0
    keep = 1.0 - dyn.share  # the shaft force's share on the shaft's support
    sh, sc = tab.shift, shift_scales(tab.n_shift, spacing, tab.load_step, tab.load_min)
    srow = np.zeros((1, 4))  # shift_at's scratch row
    plain = ph.w_acc == 0.0 and ph.slip == 0.0
    psi_ref, half_w, n_ref = ph.psi_ref, 0.5 * ph.w_dt, ph.n_ref
    n = brg.n_balls
    dt = ph.dt
    cosv = np.empty(n)
    offv = np.empty(n)
    knv = np.empty(n)
    cx = np.empty(2 * BLOCK + 1)
    ckb = np.empty(2 * BLOCK + 1)
    cce = np.empty(2 * BLOCK + 1)
    cnlz = np.empty(2 * BLOCK + 1, dtype=np.int64)
    cfs = np.zeros(2 * BLOCK + 1)  # the shaft force at the stages (0 without forcing)
    xs, vs, xh, vh, xg = state[0], state[1], state[2], state[3], state[4]  # xg: Eq. 22 guess
    half = 0.5 * dt
    p = np.int64(0)  # not the literal 0: pulse_at compiled once (linear_map.integrate_map)
    done = 0
    while done < n_steps:
        nb = min(BLOCK, n_steps - done)
        for j in range(2 * nb + 1):
            if plain:  # the linear phase of half_step_angle, without its branches
                psi = psi_ref + half_w * (2 * (n0 + done) + j - 2 * n_ref)
            else:
                psi = half_step_angle(ph, 2 * (n0 + done) + j)
            w = -1
            if has_windows:
                w, w0 = window_at((2 * (n0 + done) + j) * half, w_t0, w_t1, w0)
            if forced:  # the stage's shaft force, for its load and its rows
                cfs[j] = shaft_force(ph, dyn, (2 * (n0 + done) + j) * 0.5)
            load, fr = 0.0, brg.radial_load
            if turning:  # the share of the shaft force the bearing's load follows
                load = dyn.share * cfs[j]
                fr += load
            if w >= 0 and direct:
                c0, c1, c2, nlz, xg = window_coefficients(
                    psi, (2 * (n0 + done) + j) * half, brg, dyn, fr, xg, cosv, offv, knv, win,
                    w0)
            elif w >= 0:
                c0, c1, c2, nlz = window_row((2 * (n0 + done) + j) * half, w_t0, w_t1, w_tab, w)
            elif direct:
                c0, c1, c2, nlz, xg = coefficients_at(psi, brg, dyn, fr, xg, cosv, offv, knv)
            else:
                c0, c1, c2, nlz = interpolate(table, n_grid, spacing, psi, np.int64(0))
                if turning:  # the table's coefficients moved to those under the load
                    d0, d1, d2 = shift_at(sh, sc, psi, load, srow)
                    c0 += d0
                    c1 += d1
                    c2 += d2
            cx[j] = c0
            ckb[j] = c1
            cce[j] = c2
            cnlz[j] = nlz
        t_blk = (n0 + done) * dt
        f1, p = pulse_at(t_blk, p, i_t0, i_dur, i_peak)
        r1 = equations.rows(dyn, cx[0], ckb[0], cce[0], f1, cfs[0] * keep)
        for b in range(nb):
            i = done + b
            t = (n0 + i) * dt
            a1s, a1h = equations.accel(r1, xs, vs, xh, vh)
            o_as[i] = a1s
            o_ah[i] = a1h
            o_nlz[i] = cnlz[2 * b]
            if full:
                o_xs[i] = xs
                o_vs[i] = vs
                o_xh[i] = xh
                o_vh[i] = vh
                o_ce[i] = cce[2 * b]
            fm, p = pulse_at(t + half, p, i_t0, i_dur, i_peak)
            rm = equations.rows(dyn, cx[2 * b + 1], ckb[2 * b + 1], cce[2 * b + 1], fm,
                                cfs[2 * b + 1] * keep)
            fe, p = pulse_at((n0 + i + 1) * dt, p, i_t0, i_dur, i_peak)  # = next step's t
            re = equations.rows(dyn, cx[2 * b + 2], ckb[2 * b + 2], cce[2 * b + 2], fe,
                                cfs[2 * b + 2] * keep)
            xs, vs, xh, vh = step_linear(xs, vs, xh, vh, r1, rm, re, dt)
            r1 = re  # the next step's first stage
        done += nb
    state[0] = xs
    state[1] = vs
    state[2] = xh
    state[3] = vh
    state[4] = xg
