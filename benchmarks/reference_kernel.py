"""The map kernel as it was before the issue "Speed where users wait" (commit 923d66c), kept
as the reference that benchmarks/bench_physics.py measures today's kernel against, side by
side in one run: each step's map row interpolated into a block buffer, then applied. It runs
on a table of n_map rows to the ball spacing (Simulator's grid with ALIGNED_MAPS = False),
as it did, with M row major in columns 0-15 (:func:`row_major` converts today's table,
whose rows hold M by its diagonals). Not used by the package.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from bearing_sim_ros.physics.kernels import equations
from bearing_sim_ros.physics.kernels.quasi_static import force_at
from bearing_sim_ros.physics.kernels.simd import MAP_COLUMNS, MATRIX_COLUMNS
from bearing_sim_ros.physics.schedule import shaft_angle

#: steps whose maps were interpolated together before they were applied
MAP_BLOCK = 1024

# The cage angles and shaft forces of the blocks as they were at commit 68a1ce4 (before
# issue 27 rewrote them in the package), frozen here with the kernel.


@njit(cache=True, nogil=True)
def block_angles(ph, n_first, nb, angs):
    """The cage angle (schedule.cage_angle_of) of steps n_first .. n_first + nb - 1 into angs, the
    same operations, with the slip clock's knot followed step by step instead of divided
    for; at steady speed without slip the linear phase alone, without the branches. The
    phase's fields are read once (a tuple's array field counts a reference at every read)."""
    psi_ref, w_dt, n_ref, w_acc, slip = ph.psi_ref, ph.w_dt, ph.n_ref, ph.w_acc, ph.slip
    if w_acc == 0.0 and slip == 0.0:
        for b in range(nb):
            angs[b] = psi_ref + w_dt * (n_first + b - n_ref)
        return
    cum, xi, k_steps, knot0, u_ref = ph.cum, ph.xi, ph.knot_steps, ph.knot0, ph.u_ref
    k = n_first // k_steps
    nxt = (k + 1) * k_steps
    for b in range(nb):
        n = n_first + b
        psi = psi_ref + w_dt * (n - n_ref)
        if w_acc != 0.0:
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


#: steps between exact evaluations of the shaft angle in :func:`block_forces`
ANCHOR = 64


@njit(cache=True)
def _rotations(ws_dt):
    """cos, sin of k omega_s dt for k = 0 .. ANCHOR, and of half a step (last row)."""
    r = np.empty((ANCHOR + 2, 2))
    for k in range(ANCHOR + 1):
        r[k, 0] = math.cos(k * ws_dt)
        r[k, 1] = math.sin(k * ws_dt)
    r[ANCHOR + 1, 0] = math.cos(0.5 * ws_dt)
    r[ANCHOR + 1, 1] = math.sin(0.5 * ws_dt)
    return r


@njit(cache=True, nogil=True)
def block_forces(ph, dyn, n_first, nb, rot, fb):
    """The shaft force at the start and the middle of steps n_first .. into fb[:, 0:2]: the
    shaft angle exact at every absolute multiple of ANCHOR steps, rotated by k omega_s dt in
    between (a ramp's acceleration is neglected over 64 steps: 3e-8 rad at 1000 rpm/s), so the
    values depend on the absolute step only."""
    anchor = -1
    ca = 0.0
    sa = 0.0
    hc, hs = rot[ANCHOR + 1, 0], rot[ANCHOR + 1, 1]
    for b in range(nb):
        n = n_first + b
        a = n - n % ANCHOR
        if a != anchor:
            anchor = a
            th = shaft_angle(ph, float(a))
            ca = math.cos(th)
            sa = math.sin(th)
        k = n - a
        c = ca * rot[k, 0] - sa * rot[k, 1]
        s = sa * rot[k, 0] + ca * rot[k, 1]
        fb[b, 0] = force_at(dyn, c, s)
        fb[b, 1] = force_at(dyn, c * hc - s * hs, s * hc + c * hs)




def row_major(maps: np.ndarray) -> np.ndarray:
    """Today's map table with M row major in columns 0-15, the layout this kernel reads."""
    out = maps.copy()
    out[:, :16] = maps[:, MATRIX_COLUMNS.ravel()]
    return out


@njit(cache=True, fastmath=True)
def reference_map_run(y, i0, i1, n0, ph, dyn, tab, out):
    """Steps n0 + i0 .. n0 + i1 - 1 (absolute) without impact force, each as
    its interpolated linear map: the hot loop of the fast path. Per block, a first pass
    interpolates every step's row (independent, vectorizable), a second applies them
    (the recurrence: one 4x4 product per step). A shaft force (forcing.*) enters as its
    value at the step's middle times the tabulated unit response (the RK4 stages would
    differ by O((omega_s dt)^2), 1e-9 of it at 2 MHz)."""
    xs, vs, xh, vh = y[0], y[1], y[2], y[3]
    mp, n_map = tab.maps, tab.n_map
    scale = n_map / tab.spacing
    inv = 1.0 / n_map
    full = out.full
    forced = dyn.forced != 0
    fm = tab.forced
    out_xs, out_vs, out_xh, out_vh = out.xs, out.vs, out.xh, out.vh
    out_as, out_ah, out_nlz, out_ce = out.a_s, out.a_h, out.n_lz, out.ce
    buf = np.empty((MAP_BLOCK, MAP_COLUMNS))
    nlz = np.empty(MAP_BLOCK, dtype=np.int8)
    angs = np.empty(MAP_BLOCK)
    fb = np.zeros((MAP_BLOCK, 6))  # force at the step start, at its middle, its response
    rot = _rotations(ph.ws_dt) if forced else np.zeros((1, 2))
    i = i0
    while i < i1:
        nb = min(MAP_BLOCK, i1 - i)
        block_angles(ph, n0 + i, nb, angs)
        if forced:
            block_forces(ph, dyn, n0 + i, nb, rot, fb)
        for b in range(nb):
            u = angs[b] * scale
            u -= n_map * math.floor(u * inv)
            j = min(int(u), n_map - 1)
            w = u - j
            lo = mp[j]
            hi = mp[j + 1]
            row = buf[b]
            for q in range(MAP_COLUMNS):
                row[q] = lo[q] + w * (hi[q] - lo[q])
            nlz[b] = lo[23] if w < 0.5 else hi[23]
            if forced:
                for q in range(4):
                    fb[b, 2 + q] = fm[j, q] + w * (fm[j + 1, q] - fm[j, q])
        for b in range(nb):
            mv = buf[b]
            # the outputs: the formulation's equations at the step start (no pulse here)
            if forced:
                r = equations.rows(dyn, mv[20], mv[21], mv[22], 0.0, fb[b, 0])
            else:  # a literal 0: the same operations as without forcing, bit for bit
                r = equations.rows(dyn, mv[20], mv[21], mv[22], 0.0, 0.0)
            a_s, a_h = equations.accel(r, xs, vs, xh, vh)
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
            if forced:
                f = fb[b, 1]
                nxs += f * fb[b, 2]
                nvs += f * fb[b, 3]
                nxh += f * fb[b, 4]
                nvh += f * fb[b, 5]
            xs, vs, xh, vh = nxs, nvs, nxh, nvh
        i += nb
    y[0], y[1], y[2], y[3] = xs, vs, xh, vh
