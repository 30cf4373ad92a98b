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

from ..schedule import cage_angle
from . import equations
from .quasi_static import table_coefficients
from .rk4 import pulse, step_linear

#: columns of a map-table row: M (4x4, row major), g (4), c0, c1, c2, N_LZ at the step start
MAP_COLUMNS = 24
#: steps whose maps are interpolated together before they are applied
MAP_BLOCK = 1024


@njit(cache=True)
def _unforced(r):
    return (0.0, r[1], r[2], r[3], r[4], 0.0, r[6], r[7], r[8], r[9])


@njit(cache=True)
def build_map(dyn, tab, w_dt, dt):
    """Fill ``tab.maps`` (n_map + 1, MAP_COLUMNS): for a step starting at cage phase
    j phi_s / n_map, the RK4 step as a linear map y_next = M y + g (M, g are the RK4 step
    applied to the unit vectors and to zero), and c0, c1, c2, N_LZ at the step start.
    Without impact force: steps with a pulse are integrated explicitly."""
    out, n_map = tab.maps, tab.n_map
    for j in range(n_map + 1):
        psi = j * tab.spacing / n_map
        c1 = table_coefficients(psi, tab)
        cm = table_coefficients(psi + 0.5 * w_dt, tab)
        ce = table_coefficients(psi + w_dt, tab)
        r1 = equations.rows(dyn, c1[0], c1[1], c1[2], 0.0)
        rm = equations.rows(dyn, cm[0], cm[1], cm[2], 0.0)
        re = equations.rows(dyn, ce[0], ce[1], ce[2], 0.0)
        g = step_linear(0.0, 0.0, 0.0, 0.0, r1, rm, re, dt)
        u1, um, ue = _unforced(r1), _unforced(rm), _unforced(re)
        for i in range(4):
            e = step_linear(1.0 if i == 0 else 0.0, 1.0 if i == 1 else 0.0,
                            1.0 if i == 2 else 0.0, 1.0 if i == 3 else 0.0, u1, um, ue, dt)
            for r in range(4):
                out[j, 4 * r + i] = e[r]
        for r in range(4):
            out[j, 16 + r] = g[r]
        out[j, 20] = c1[0]
        out[j, 21] = c1[1]
        out[j, 22] = c1[2]
        out[j, 23] = c1[3]


@njit(cache=True, fastmath=True)
def map_run(y, i0, i1, n0, ph, dyn, tab, out):
    """Steps n0 + i0 .. n0 + i1 - 1 (absolute) without impact force, each as
    its interpolated linear map: the hot loop of the fast path. Per block, a first pass
    interpolates every step's row (independent, vectorizable), a second applies them
    (the recurrence: one 4x4 product per step)."""
    xs, vs, xh, vh = y[0], y[1], y[2], y[3]
    mp, n_map = tab.maps, tab.n_map
    scale = n_map / tab.spacing
    inv = 1.0 / n_map
    full = out.full
    out_xs, out_vs, out_xh, out_vh = out.xs, out.vs, out.xh, out.vh
    out_as, out_ah, out_nlz, out_ce = out.a_s, out.a_h, out.n_lz, out.ce
    buf = np.empty((MAP_BLOCK, MAP_COLUMNS))
    nlz = np.empty(MAP_BLOCK, dtype=np.int8)
    i = i0
    while i < i1:
        nb = min(MAP_BLOCK, i1 - i)
        for b in range(nb):
            u = cage_angle(ph, n0 + i + b) * scale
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
            # the outputs: the formulation's equations at the step start (no pulse here)
            a_s, a_h = equations.accel(equations.rows(dyn, mv[20], mv[21], mv[22], 0.0),
                                       xs, vs, xh, vh)
            out_as[i + b] = a_s
            out_ah[i + b] = a_h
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
def integrate_map(state, n0, n_steps, ph, dyn, tab, pulses, out):
    """The fast path: runs of steps without impact force go through :func:`map_run`; a
    step during an impact pulse is integrated explicitly (coefficients from the phase
    table, the pulse at the stage times). Same state and outputs as
    :func:`.rk4.integrate_explicit`. Whether a step is explicit depends on its absolute
    time only, so any chunking gives the same samples."""
    dt = ph.dt
    wdt = ph.w_dt
    half = 0.5 * dt
    mp, n_map = tab.maps, tab.n_map
    scale = n_map / tab.spacing
    inv = 1.0 / n_map
    p_t0, p_dur = pulses.t0, pulses.duration
    n_p = p_t0.shape[0]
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
            map_run(state, i, stop, n0, ph, dyn, tab, out)
            i = stop
            continue
        # step i overlaps a pulse: explicit RK4
        xs, vs, xh, vh = state[0], state[1], state[2], state[3]
        t = (n0 + i) * dt
        t_next = (n0 + i + 1) * dt
        psi = cage_angle(ph, n0 + i)
        u = psi * scale
        u -= n_map * math.floor(u * inv)
        j = min(int(u), n_map - 1)
        w = u - j
        a = mp[j]
        b = mp[j + 1]
        f1, p = pulse(t, p, pulses)
        r1 = equations.rows(dyn, a[20] + w * (b[20] - a[20]), a[21] + w * (b[21] - a[21]),
                            a[22] + w * (b[22] - a[22]), f1)
        a1s, a1h = equations.accel(r1, xs, vs, xh, vh)
        out.a_s[i] = a1s
        out.a_h[i] = a1h
        out.n_lz[i] = a[23] if w < 0.5 else b[23]
        if out.full:
            out.xs[i] = xs
            out.vs[i] = vs
            out.xh[i] = xh
            out.vh[i] = vh
            out.ce[i] = a[22] + w * (b[22] - a[22])
        cm = table_coefficients(psi + 0.5 * wdt, tab)
        ce = table_coefficients(psi + wdt, tab)
        fm, p = pulse(t + half, p, pulses)
        fe, p = pulse(t_next, p, pulses)
        xs, vs, xh, vh = step_linear(xs, vs, xh, vh, r1,
                                     equations.rows(dyn, cm[0], cm[1], cm[2], fm),
                                     equations.rows(dyn, ce[0], ce[1], ce[2], fe), dt)
        state[0], state[1], state[2], state[3] = xs, vs, xh, vh
        i += 1
