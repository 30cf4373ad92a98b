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
from bearing_sim_ros.physics.kernels.linear_map import _rotations, block_angles, block_forces
from bearing_sim_ros.physics.kernels.simd import MAP_COLUMNS, MATRIX_COLUMNS

#: steps whose maps were interpolated together before they were applied
MAP_BLOCK = 1024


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
