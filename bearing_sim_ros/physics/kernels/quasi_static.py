"""Quasi-static load distribution, Eq. 20-22, and its table over one ball spacing.

Everything arrives as the NamedTuples of :mod:`.types`. The faults' compiled
contributions (ball sink, contact constant inside the fault) are called here.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..faults.outer_race import ball_in_defect
from ..faults.sink import sink_depth
from ..schedule import half_step_angle, shaft_angle
from . import equations
from .simd import shift_row


@njit(cache=True)
def _balance(x, cosv, offv, knv, n, fr):
    """(g, dg/dx) of Eq. 22's balance g(x) = sum_i K_n,i [x cos psi_i - o_i]_+^1.5 cos psi_i
    - F_r."""
    g = -fr
    dg = 0.0
    for i in range(n):
        d = x * cosv[i] - offv[i]
        if d > 0.0:
            sq = math.sqrt(d)
            g += knv[i] * d * sq * cosv[i]
            dg += 1.5 * knv[i] * sq * cosv[i] * cosv[i]
    return g, dg


@njit(cache=True)
def solve_approach(cosv, offv, knv, n, fr, x_guess):
    """Solve Eq. 22 for the relative approach x (m) of the rings.

    sum_i K_n,i [x cos psi_i - o_i]_+^1.5 cos psi_i = F_r, for the n balls given
    by their cos psi_i, offsets o_i = p_d/2 + h_s,i + h_min (Eq. 21) and K_n,i.
    The left side increases with x. With offsets >= 0 only balls with cos psi_i > 0 carry
    load and it is convex, so Newton's method started on the right of the root decreases
    monotonically to it; the start is the warm guess if it lies right of the root, else an
    upper bound from the most favourably placed ball carrying the whole load (and, with a
    negative clearance, the approach at which the balls across the load line unload). A
    preload (o_i < 0) loads balls with cos psi_i <= 0 too and the balance is no longer
    convex: the iterates then stay in a bracket, halving it when a Newton step leaves it,
    and start from the warm guess wherever it lies in the bracket (a guess near the root
    takes 2-3 steps; from the upper bound it took 10-15).
    """
    best = -1
    for i in range(n):
        if cosv[i] > 0.0 and (best < 0 or cosv[i] > cosv[best]):
            best = i
    c = cosv[best]
    x_hi = (offv[best] + (fr / (knv[best] * c)) ** (2.0 / 3.0)) / c
    for i in range(n):
        if cosv[i] < 0.0 and offv[i] < 0.0 and offv[i] / cosv[i] > x_hi:
            x_hi = offv[i] / cosv[i]
    x = x_hi
    if x_guess > 0.0 and x_guess < x_hi:
        if _balance(x_guess, cosv, offv, knv, n, fr)[0] >= 0.0:
            x = x_guess
    preload = False
    for i in range(n):
        if offv[i] < 0.0:
            preload = True
    if not preload:  # convex: plain Newton from the right, decreasing to the root
        for _ in range(200):
            g, dg = _balance(x, cosv, offv, knv, n, fr)
            step = g / dg
            x_new = x - step
            if not (step > 1e-14 * x):
                if x_new > 0.0 and step > 0.0:
                    x = x_new
                break
            x = x_new
        return x
    hi = x_hi
    lo = 0.0
    if _balance(lo, cosv, offv, knv, n, fr)[0] > 0.0:
        lo = -x_hi
    if lo < x_guess < hi:  # a warm start on either side: the bracket keeps it safe
        x = x_guess
    for _ in range(200):
        g, dg = _balance(x, cosv, offv, knv, n, fr)
        if g > 0.0:
            hi = x
        else:
            lo = x
        if not (dg > 0.0):
            x = 0.5 * (lo + hi)
            continue
        step = g / dg
        x_new = x - step
        if not (abs(step) > 1e-14 * abs(x)):
            if lo < x_new < hi or (x_new > 0.0 and step > 0.0):
                x = x_new
            break
        if not (lo < x_new < hi):
            x_new = 0.5 * (lo + hi)
        x = x_new
    return x


@njit(cache=True)
def place_balls(psi, k, cosv, offv, knv):
    """Every ball's cos psi_i, offset (Eq. 21, with the sink of a stationary defect) and
    K_n at cage angle ``psi``; returns (index of the ball in a defect or -1, its sink)."""
    n = k.n_balls
    outer = k.outer
    in_defect = -1
    hs = 0.0
    for i in range(n):
        ang = psi + i * k.spacing
        cosv[i] = math.cos(ang)
        offv[i] = k.offset
        knv[i] = k.kn
        if outer.count > 0:
            inside, h = ball_in_defect(outer, ang)
            if inside:
                in_defect = i
                hs = h
                offv[i] = k.offset + hs
                knv[i] = outer.kn
    return in_defect, hs


@njit(cache=True)
def solve_signed(cosv, offv, knv, n, fr, x_guess):
    """:func:`solve_approach` for a load of either sign: a negative one (the rotor's force
    lifting the shaft beyond F_r, forcing.load_following) is the positive one with every
    ball's cos psi_i negated, the approach negated (x cos psi_i - o_i is the same);
    ``cosv`` is left as it came."""
    if fr >= 0.0:
        return solve_approach(cosv, offv, knv, n, fr, x_guess)
    for i in range(n):
        cosv[i] = -cosv[i]
    x = -solve_approach(cosv, offv, knv, n, -fr, -x_guess)
    for i in range(n):
        cosv[i] = -cosv[i]
    return x


@njit(cache=True)
def solve_loads(k, fr, x_guess, cosv, offv, knv, in_defect, hs):
    """Eq. 22 under the radial load ``fr`` (N, either sign) for the balls placed by
    :func:`place_balls` (and the moving defects' windows); the 8 values of
    :func:`quasi_static`."""
    n = k.n_balls
    x = solve_signed(cosv, offv, knv, n, fr, x_guess)
    kb = 0.0
    ce = 0.0
    nlz = 0
    f_def = 0.0
    s_cos = 0.0
    for i in range(n):
        d = x * cosv[i] - offv[i]
        if d > 0.0:
            sq = math.sqrt(d)
            f = knv[i] * d * sq
            c2 = cosv[i] * cosv[i]
            kb += 1.5 * knv[i] * sq * c2
            ce += k.damping_coef * f ** k.damping_exp * c2
            nlz += 1
            s_cos += cosv[i]
            if i == in_defect:
                f_def = f
    return x, kb, ce, nlz, hs, f_def, in_defect, s_cos


@njit(cache=True)
def quasi_static(psi, k, x_guess, cosv, offv, knv):
    """Quasi-static state at cage angle ``psi`` (rad, ball 1 from the load line).

    ``k`` is a BearingConstants. Returns (x_q (m), K_b (N/m), C_e (N s/m), N_LZ, h_s (m)
    and F (N) of the ball in the defect, index of that ball or -1, S = sum of cos psi_i over
    the loaded balls); ``cosv``, ``offv``, ``knv`` (length Z) receive every ball's cos psi_i,
    offset and K_n. Ball i (0-based) sits at psi + i phi_s (Sec. 3.1: ball 1 moves towards
    ball 2's place). K_b = sum K_i cos^2 psi_i with K_i of Eq. 19 at the ball's load;
    C_e = sum c_e,i cos^2 psi_i (Eq. 32).
    """
    return quasi_static_at(psi, k, k.radial_load, x_guess, cosv, offv, knv)


@njit(cache=True)
def quasi_static_at(psi, k, fr, x_guess, cosv, offv, knv):
    """:func:`quasi_static` under the radial load ``fr`` (N) instead of F_r."""
    in_defect, hs = place_balls(psi, k, cosv, offv, knv)
    return solve_loads(k, fr, x_guess, cosv, offv, knv, in_defect, hs)


@njit(cache=True)
def window_at(t, t0s, t1s, w0):
    """(index of a window holding a ball at time t or -1, the first window not yet over),
    for windows starting at t0s and ending at t1s (the arrays of a Windows: a loop that
    takes them out of the tuple once does not pay numba's reference counting of a tuple's
    field at every step)."""
    n = t0s.shape[0]
    while w0 < n and t1s[w0] <= t:
        w0 += 1
    for w in range(w0, n):
        if t0s[w] > t:
            break
        if t < t1s[w]:
            return w, w0
    return -1, w0


@njit(cache=True)
def cell(n_grid, u):
    """(row j, weight u - j) of fractional row u in [0, n_grid] on a grid of n_grid
    intervals (u rounded up to n_grid: the last interval)."""
    j = int(u)
    if j >= n_grid:
        j = n_grid - 1
    elif j < 0:
        j = 0
    return j, u - j


@njit(cache=True)
def window_row(t, t0s, t1s, tables, w):
    """c0, c1, c2 (linear interpolation) and N_LZ (nearest) at time t from the table of
    window w (its first window if several overlap: its table holds them all); ``tables``
    the Windows' (n, WINDOW_GRID + 1, 4) array, read element by element."""
    g = tables.shape[1] - 1
    j, x = cell(g, (t - t0s[w]) / (t1s[w] - t0s[w]) * g)
    xq = tables[w, j, 0] + x * (tables[w, j + 1, 0] - tables[w, j, 0])
    kb = tables[w, j, 1] + x * (tables[w, j + 1, 1] - tables[w, j, 1])
    ce = tables[w, j, 2] + x * (tables[w, j + 1, 2] - tables[w, j, 2])
    nlz = tables[w, j, 3] if x < 0.5 else tables[w, j + 1, 3]
    return xq, kb, ce, np.int64(nlz)


#: the solved points of a window's table lie at most this many steps apart (a 1 mm defect's
#: windows of 1,700 steps have 3.3 between their 513 points: 2.3e-4 relative RMS against Eq.
#: 22 at every stage, docs/validation.md)
WINDOW_STEPS_PER_POINT = 2.0


@njit(cache=True, nogil=True)
def fill_window_tables(win, first, ph, k, dyn):
    """Fill the tables of windows first.. (kernels/types.Windows.table): Eq. 22 solved
    with the sinks of every window active at each grid time, at the cage angle of that time
    (``ph`` must cover the windows' steps). A short window is solved at every ``stride``-th
    point of its grid (WINDOW_GRID intervals), the largest power of 2 that leaves its solved
    points at most WINDOW_STEPS_PER_POINT steps apart (a CWRU window of 225 steps: every
    4th), and the rows
    in between are the straight line between the solved ones (the values the linear
    interpolation of window_row reads there anyway; N_LZ the nearer solved row's): what
    the steps read changes by the curvature of the coefficients over a step, and windows of
    WINDOW_GRID steps or more are solved at every point as before."""
    n = k.n_balls
    cosv = np.empty(n)
    offv = np.empty(n)
    knv = np.empty(n)
    dt = ph.dt
    for w in range(first, win.t0.shape[0]):
        tab = win.table[w]
        g = tab.shape[0] - 1
        steps = (win.t1[w] - win.t0[w]) / dt
        stride = 1
        while g % (2 * stride) == 0 and 2 * stride * steps <= WINDOW_STEPS_PER_POINT * g:
            stride *= 2
        xg = -1.0
        for j in range(0, g + 1, stride):
            t = win.t0[w] + (win.t1[w] - win.t0[w]) * j / g
            if j == g:
                t = win.t1[w] - 1e-3 * (win.t1[w] - win.t0[w]) / g  # inside, not at the exit
            psi = half_step_angle(ph, 2.0 * t / dt)
            c0, c1, c2, nlz, xg = window_coefficients(psi, t, k, dyn, turned_load(ph, dyn, k,
                                                                                  t / dt),
                                                      xg, cosv, offv, knv, win,
                                                      np.int64(0))
            tab[j, 0] = c0
            tab[j, 1] = c1
            tab[j, 2] = c2
            tab[j, 3] = nlz
            if j > 0 and stride > 1:  # the rows since the last solved one
                j0 = j - stride
                for q in range(1, stride):
                    x = q / stride
                    for c in range(3):
                        tab[j0 + q, c] = tab[j0, c] + x * (tab[j, c] - tab[j0, c])
                    tab[j0 + q, 3] = tab[j0, 3] if 2 * q < stride else tab[j, 3]


@njit(cache=True)
def turned_load(ph, dyn, k, s):
    """The bearing's quasi-static load (N) at absolute step position s: F_r, plus the share
    of the shaft force it follows (DynamicsConstants.share, forcing.load_following)."""
    if dyn.share == 0.0:
        return k.radial_load
    return k.radial_load + dyn.share * shaft_force(ph, dyn, s)


@njit(cache=True)
def window_coefficients(psi, t, k, dyn, fr, x_guess, cosv, offv, knv, win, w0):
    """As :func:`coefficients` under the load ``fr`` (N), with the sinks of the moving
    defects that hold a ball at time t (faults/inner_race.py, faults/rolling_element.py)
    added to those balls."""
    in_defect, hs = place_balls(psi, k, cosv, offv, knv)
    for w in range(w0, win.t0.shape[0]):
        if win.t0[w] > t:
            break
        if t < win.t1[w]:
            rel = win.theta_d[w] * (t - win.t0[w]) / (win.t1[w] - win.t0[w])
            b = win.ball[w]
            offv[b] += sink_depth(rel, win.theta_d[w], win.s_t[w], win.ratio[w], win.q[w],
                                  win.p[w])
            knv[b] = win.kn[w]
    x, kb, ce, nlz, hs, fd, idx, s_cos = solve_loads(k, fr, x_guess, cosv, offv, knv,
                                                     in_defect, hs)
    c0, c1, c2 = equations.coefficients(dyn, x, kb, ce, nlz, s_cos)
    return c0, c1, c2, np.int64(nlz), x


@njit(cache=True)
def shaft_force(ph, dyn, s):
    """The rotor's force on the shaft (N, along the load line) at absolute step position s:
    Re(f1 e^(i theta)) + Re(f2 e^(2 i theta)), theta the shaft angle (forcing.*)."""
    if dyn.forced == 0:
        return 0.0
    th = shaft_angle(ph, s)
    return force_at(dyn, math.cos(th), math.sin(th))


@njit(cache=True)
def force_at(dyn, c, s):
    """Re(f1 e^(i theta)) + Re(f2 e^(2 i theta)) for cos theta = c, sin theta = s."""
    return (dyn.f1_re * c - dyn.f1_im * s) + (dyn.f2_re * (c * c - s * s)
                                              - dyn.f2_im * (2.0 * c * s))


@njit(cache=True)
def ball_force(psi, k, deltas, ball, load):
    """Quasi-static load (N) of ball ``ball`` (0-based) standing at angle psi, the bearing's
    balls at psi + (j - ball) phi_s, under the radial load ``load`` (Eq. 22). With the balls'
    diameter deviations ``deltas`` (any non-zero: bearing.ball_size_spread) ball j's offset
    is smaller by deltas[j] / 2 (a larger ball closes the clearance) and a stationary
    defect's sink is left out (the ball is at a defect's entry); without, the balls are
    placed as the phase table places them (:func:`place_balls`)."""
    if load <= 0.0:
        return 0.0
    n = k.n_balls
    cosv, offv, knv = np.empty(n), np.empty(n), np.empty(n)
    sized = False
    for j in range(n):
        if deltas[j] != 0.0:
            sized = True
    if sized:
        for j in range(n):
            cosv[j] = math.cos(psi + (j - ball) * k.spacing)
            offv[j] = k.offset - 0.5 * deltas[j]
            knv[j] = k.kn
        i = ball
    else:
        place_balls(psi, k, cosv, offv, knv)
        i = 0
    x = solve_approach(cosv, offv, knv, n, load, -1.0)
    d = x * cosv[i] - offv[i]
    return knv[i] * d * math.sqrt(d) if d > 0.0 else 0.0


@njit(cache=True)
def ball_force_grid(psis, loads, k, deltas, ball, out):
    """out[a, b] = :func:`ball_force` at angle psis[b] under the load loads[a] (a table at
    compiled speed: a ball's rough rolling tabulates its load over angle and load)."""
    for a in range(loads.shape[0]):
        for b in range(psis.shape[0]):
            out[a, b] = ball_force(psis[b], k, deltas, ball, loads[a])


@njit(cache=True)
def ball_loads(psi, k, cosv, offv, knv, out_force):
    """Per-ball contact force (N) at cage angle ``psi`` into ``out_force``; returns x."""
    x = quasi_static(psi, k, -1.0, cosv, offv, knv)[0]
    for i in range(k.n_balls):
        d = x * cosv[i] - offv[i]
        out_force[i] = knv[i] * d * math.sqrt(d) if d > 0.0 else 0.0
    return x


@njit(cache=True)
def coefficients(psi, k, dyn, x_guess, cosv, offv, knv):
    """The formulation's coefficients (c0, c1, c2 = C_e) and N_LZ at cage angle ``psi``,
    from Eq. 22 solved there (kernels/equations.py picks them from the solution)."""
    return coefficients_at(psi, k, dyn, k.radial_load, x_guess, cosv, offv, knv)


@njit(cache=True)
def coefficients_at(psi, k, dyn, fr, x_guess, cosv, offv, knv):
    """:func:`coefficients` from Eq. 22 under the radial load ``fr`` (N)."""
    x, kb, ce, nlz, hs, fd, idx, s_cos = quasi_static_at(psi, k, fr, x_guess, cosv, offv,
                                                         knv)
    c0, c1, c2 = equations.coefficients(dyn, x, kb, ce, nlz, s_cos)
    return c0, c1, c2, np.int64(nlz), x


#: grid points of the phase table solved in one warm-started run (the runs may go in
#: parallel threads; a constant, so the table is the same whatever the number of threads)
TABLE_BLOCK = 2048


@njit(cache=True, nogil=True)
def build_table(k, dyn, n_grid, table, j0, j1):
    """Rows j0 .. j1 - 1 of the phase table (n_grid + 1, 4): the formulation's coefficients
    c0, c1, c2 and N_LZ on a uniform grid of cage phases over one ball spacing [0, phi_s]
    (at steady conditions, and with stationary faults, the solution repeats with phi_s).
    Blocks of TABLE_BLOCK rows from j0 (a multiple of it) each warm-start Newton from their
    previous point, the first from the bound."""
    n = k.n_balls
    cosv = np.empty(n)
    offv = np.empty(n)
    knv = np.empty(n)
    h = k.spacing / n_grid
    x = -1.0
    for j in range(j0, j1):
        if j % TABLE_BLOCK == 0:
            x = -1.0
        c0, c1, c2, nlz, x = coefficients(j * h, k, dyn, x, cosv, offv, knv)
        table[j, 0] = c0
        table[j, 1] = c1
        table[j, 2] = c2
        table[j, 3] = nlz


@njit(cache=True)
def interpolate(table, n_grid, spacing, psi, col):
    """Columns col, col + 1, col + 2 (linear interpolation) and col + 3 (nearest: N_LZ) of
    a table over one ball spacing at cage angle ``psi``."""
    return interpolate_scaled(table, n_grid, n_grid / spacing, 1.0 / n_grid, psi, col)


@njit(cache=True)
def interpolate_scaled(table, n_grid, scale, inv, psi, col):
    """:func:`interpolate` with its two quotients given, ``scale`` = n_grid / spacing and
    ``inv`` = 1 / n_grid (the same values: a loop computes them once; each division is a
    long wait in an explicit step's chain)."""
    u = psi * scale
    u -= n_grid * math.floor(u * inv)
    return row_at(table, n_grid, u, col)


@njit(cache=True)
def row_at(table, n_grid, u, col):
    """Columns col .. col + 2 of ``table`` interpolated at fractional row u in [0, n_grid]
    and column col + 3 at the nearest row."""
    j, w = cell(n_grid, u)
    # element reads, not row views (a view counts a reference at every call)
    xq = table[j, col] + w * (table[j + 1, col] - table[j, col])
    kb = table[j, col + 1] + w * (table[j + 1, col + 1] - table[j, col + 1])
    ce = table[j, col + 2] + w * (table[j + 1, col + 2] - table[j, col + 2])
    nlz = table[j, col + 3] if w < 0.5 else table[j + 1, col + 3]
    return xq, kb, ce, np.int64(nlz)


#: cage phases of the shift table (Tables.shift) per phase-table row: the shift is smooth in
#: the phase but for a stationary defect's entry (its K_n), which it smears over this many
#: rows (4 us at a 2 MHz step; the 3.25 kHz mode's period is 300 us)
SHIFT_STRIDE = 4
#: loads of the shift table, uniform over +- the share of the shaft force's amplitude
#: (docs/validation.md: the table against Eq. 22 solved at the load)
SHIFT_LOADS = 9


@njit(cache=True, nogil=True)
def build_shift_table(k, dyn, shift, n_shift, spacing, load_min, load_step, j0, j1):
    """Rows j0 .. j1 - 1 of the shift table (n_shift + 1, n_loads + 2, 4): at cage phase
    j spacing / n_shift and the load F = F_r + load_min + i load_step in column i + 1,
    the formulation's c0 (x_q), c1 (K_b) and c2 (C_e) under F minus those under F_r
    (Eq. 22 with the stationary defects' sinks, both; the fourth, 0, left as the caller's
    zeros: a row of a load is one 4-vector); columns 0 and n_loads + 1 extend the
    ends linearly (so that :func:`shift_at` reads four columns without a test). Each
    load's Newton run warm-starts from the row before and restarts every TABLE_BLOCK rows
    (the same table for any split)."""
    n = k.n_balls
    n_loads = shift.shape[1] - 2
    cosv = np.empty(n)
    offv = np.empty(n)
    knv = np.empty(n)
    guess = np.full(n_loads + 1, -1.0)
    fr = k.radial_load
    for j in range(j0, j1):
        if j % TABLE_BLOCK == 0:
            guess[:] = -1.0
        psi = j * spacing / n_shift
        a0, a1, a2, nlz, x = coefficients_at(psi, k, dyn, fr, guess[n_loads], cosv, offv,
                                             knv)
        guess[n_loads] = x
        for i in range(n_loads):
            c0, c1, c2, nlz, x = coefficients_at(psi, k, dyn, fr + load_min + i * load_step,
                                                 guess[i], cosv, offv, knv)
            guess[i] = x
            shift[j, i + 1, 0] = c0 - a0
            shift[j, i + 1, 1] = c1 - a1
            shift[j, i + 1, 2] = c2 - a2
        for c in range(3):
            shift[j, 0, c] = 2.0 * shift[j, 1, c] - shift[j, 2, c]
            shift[j, n_loads + 1, c] = 2.0 * shift[j, n_loads, c] - shift[j, n_loads - 1, c]


@njit(cache=True)
def shift_scales(n_shift, spacing, load_step, load_min):
    """The quotients :func:`shift_at` reads: (n_shift / spacing, 1 / n_shift, load_min,
    1 / load_step), once per loop."""
    return np.array((n_shift / spacing, 1.0 / n_shift, load_min,
                     1.0 / load_step if load_step > 0.0 else 0.0))


@njit(cache=True)
def shift_weights(shift, sc, psi, load):
    """Where :func:`shift_at` reads the shift table at phase psi and that load: (row j, its
    weight w against row j + 1, the first of the four load columns i, and their
    Catmull-Rom weights wa .. wd)."""
    n_shift = shift.shape[0] - 1
    u = psi * sc[0]
    u -= n_shift * math.floor(u * sc[1])
    j, w = cell(n_shift, u)
    i, z = cell(shift.shape[1] - 3, (load - sc[2]) * sc[3])  # columns i .. i + 3
    z2 = z * z
    z3 = z2 * z
    wa = 0.5 * (2.0 * z2 - z3 - z)
    wb = 0.5 * (3.0 * z3 - 5.0 * z2 + 2.0)
    wc = 0.5 * (4.0 * z2 - 3.0 * z3 + z)
    wd = 0.5 * (z3 - z2)
    return j, w, i, wa, wb, wc, wd


@njit(cache=True)
def shift_at(shift, sc, psi, load, row):
    """(c0, c1, c2 shifts): the formulation's x_q (m), K_b (N/m) and C_e (N s/m) under
    F_r + load minus those under F_r, from the shift table (n_shift + 1 rows): linear in
    the phase, a Catmull-Rom cubic in the load (continuous in its slope, as x_q(F) is: a
    piecewise-linear one put a kink in the force each time the load crossed a node, which
    rang the housing at 1 kHz); ``sc`` from :func:`shift_scales`. A load beyond the
    table's range extends its ends. Read as the map kernel reads it (simd.shift_row, the
    three columns at once), through ``row``, a (1, 4) scratch the caller allocates once."""
    j, w, i, wa, wb, wc, wd = shift_weights(shift, sc, psi, load)
    shift_row(shift, j, i, w, wa, wb, wc, wd, row, np.int64(0))
    return row[0, 0], row[0, 1], row[0, 2]
