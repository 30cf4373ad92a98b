"""A localized defect on one ball (``ball_defect.*``): it spins with the ball and strikes
the outer and the inner race in turn, once each per spin revolution: 2 x BSF, modulated by
the ball's way through the load zone once per cage revolution (sidebands at FTF: Randall &
Antoni, MSSP 25 (2011) 485-520, Sec. 2.1; Sawalhi & Randall, MSSP 22 (2008) 1924-1951).

The defect is the carrier of the sink law (physics/geometry.py): the race rolls over the
ball's defect, so the race surface sinks into it by q (1 - cos beta) + p (1 - cos theta)
with the ball's radius as the carrier and the race's (convex inner, concave outer) as the
rolling body. The spin angle relative to the cage is phi = phi_0 + psi (D_p + d) / d (pure
rolling on the outer race: BSF / FTF = (D_p + d) / d). In Eq. 5-16 the pivot radius is R_b
and the relative speed the surface speed of the spin, omega_R R_b (docs/model.md "Ball").
"""

from __future__ import annotations

import bisect
import functools
import math
import threading

import numpy as np
from numba import njit

from ..geometry import BALL_INNER, BALL_OUTER, defect_geometry, radii
from ..kinematics import Kinematics
from ..noise import NormalStream
from ..parameters import ball_mass
from ..schedule import CageSchedule, cage_angle_of, shaft_angle_of
from .base import BallForce
from .impact import Impact, impact
from .moving import MovingDefect, Track

#: points of the ball's load around the bearing (rough rolling's modulation)
LOAD_GRID = 180
#: intervals of the resultant load's range over a shaft turn (rough rolling under a load
#: that turns with the shaft: forcing.bearing_share)
TURN_LOAD_GRID = 32
#: intervals of the shaft's turn at which the resultant's magnitude and angle are tabulated
TURN_GRID = 720
#: time between the points at which the rough rolling's load factor is computed (s; linear
#: in between, at least every step)
TURN_NODE_TIME = 16e-6
#: steps per block of the rough rolling's noise (each block seeded by its index)
NOISE_BLOCK = 1 << 16
#: sweeps of a wandering spin axis per block (each block seeded by its index)
SWEEP_BLOCK = 1024


@njit(cache=True, nogil=True)
def _rough_factor(psi, th, offset, table, l0, dl, turning):
    """The rough rolling's load factor at cage angle ``psi`` and shaft angle ``th`` (rad):
    ``turning`` holds the resultant's magnitude L and angle a (unwrapped) at the TURN_GRID + 1
    shaft angles 0 .. 2 pi (rows 0 and 1), read linearly; the factor is ``table``'s at (L,
    ball angle psi + offset - a), bilinear: rows L = l0 + k dl, columns the LOAD_GRID
    intervals over -pi .. pi."""
    g = table.shape[1] - 1
    rows = table.shape[0] - 1
    gt = turning.shape[1] - 1
    turn = 1.0 / (2.0 * math.pi)
    ft = th * turn
    ut = (ft - math.floor(ft)) * gt
    it = min(int(ut), gt - 1)
    wt = ut - it
    lv = turning[0, it] + wt * (turning[0, it + 1] - turning[0, it])
    av = turning[1, it] + wt * (turning[1, it + 1] - turning[1, it])
    f = (psi + offset - av + math.pi) * turn
    u = (f - math.floor(f)) * g
    j = min(int(u), g - 1)
    w = u - j
    r = min(max((lv - l0) / dl, 0.0), float(rows))
    k = min(int(r), rows - 1)
    v = r - k
    lo = table[k, j] + w * (table[k, j + 1] - table[k, j])
    hi = table[k + 1, j] + w * (table[k + 1, j + 1] - table[k + 1, j])
    return lo + v * (hi - lo)


@njit(cache=True, nogil=True)
def _add_rough(ph, n0, offset, table, l0, dl, turning, every, rms, noise, a_h):
    """a_h[i] += noise[i] times rms times the load factor at step n0 + i: the factor
    (:func:`_rough_factor`) at the absolute steps that are multiples of ``every`` (``ph``
    covers them: from the last before n0 to the first after the run), linear in between
    (a function of the absolute step: any chunking gives the same). The ball crosses a
    column of the table in about a thousand steps; ``every`` steps are a few microseconds."""
    n = a_h.shape[0]
    if n == 0:
        return
    first = n0 // every
    last = (n0 + n - 1) // every + 1
    nodes = np.empty(last - first + 1)
    psi_ref, w_dt, n_ref, w_acc, slip, u_ref = ph.psi_ref, ph.w_dt, ph.n_ref, ph.w_acc, \
        ph.slip, ph.u_ref
    knot_steps, knot0, cum, xi = ph.knot_steps, ph.knot0, ph.cum, ph.xi
    th_ref, ws_dt, ws_acc = ph.th_ref, ph.ws_dt, ph.ws_acc
    for m in range(first, last + 1):
        s = m * every
        psi = cage_angle_of(psi_ref, w_dt, n_ref, w_acc, slip, u_ref, knot_steps, knot0,
                            cum, xi, s)
        th = shaft_angle_of(th_ref, ws_dt, ws_acc, n_ref, float(s))
        nodes[m - first] = _rough_factor(psi, th, offset, table, l0, dl, turning)
    inv = 1.0 / every
    i = 0
    while i < n:
        m = (n0 + i) // every
        f0 = nodes[m - first]
        df = (nodes[m - first + 1] - f0) * inv
        r0 = n0 + i - m * every
        end = min(n, (m + 1) * every - n0)
        for q in range(i, end):
            a_h[q] += noise[q] * (rms * (f0 + df * (r0 + q - i)))
        i = end


class SweepClock:
    """The sweeps of a wandering spin axis: sweep k lasts ``sweep`` times a uniform 0.5-1.5
    (seeded), drawn in blocks of SWEEP_BLOCK sweeps from their own seeds; t = 0 is halfway
    through sweep 0 (the defect on the track's equator, where ball_defect.angle_deg places
    it). Only each block's start is kept (grown on demand), so a long run costs a float per
    block, and one clock serves every parameter set of a run (:func:`sweep_clock`)."""

    def __init__(self, sweep: float, seed: int) -> None:
        self.sweep, self.seed = sweep, seed
        self._starts: list[float] = []  # the blocks' start times (s)
        self._block: tuple[int, np.ndarray] | None = None  # a block's sweep edges (s)
        self._lock = threading.Lock()

    def _lengths(self, b: int) -> np.ndarray:
        rng = np.random.Generator(np.random.PCG64([self.seed, 17, b]))
        return self.sweep * rng.uniform(0.5, 1.5, SWEEP_BLOCK)

    def at(self, t: float) -> tuple[int, float]:
        """(sweep index k, fraction of sweep k done) at time ``t`` (s, >= 0)."""
        with self._lock:  # shared by the runs of a process (a dataset's threads)
            starts = self._starts
            if not starts:
                starts.append(-0.5 * float(self._lengths(0)[0]))
            while starts[-1] <= t:
                starts.append(starts[-1] + float(self._lengths(len(starts) - 1).sum()))
            b = max(0, bisect.bisect_right(starts, t) - 1)
            if self._block is None or self._block[0] != b:
                edges = starts[b] + np.concatenate([[0.0], np.cumsum(self._lengths(b))])
                self._block = (b, edges)
            edges = self._block[1]
        j = min(max(int(np.searchsorted(edges, t, side="right")) - 1, 0), SWEEP_BLOCK - 1)
        return b * SWEEP_BLOCK + j, (t - edges[j]) / (edges[j + 1] - edges[j])


@functools.lru_cache(maxsize=8)
def sweep_clock(sweep: float, seed: int) -> SweepClock:
    """The clock of (``sweep``, ``seed``): shared by the derived faults of every parameter
    change of a run, so that a change late in a long run does not redraw its sweeps."""
    return SweepClock(sweep, seed)


class BallDefect(MovingDefect):
    """The defect on ball ``ball_defect.ball``, derived for one parameter set."""

    name = "rolling_element"
    label = "rolling element"

    def __init__(self, params, kin: Kinematics, kn: float, kn_edges: tuple[float, float],
                 ball_force: BallForce) -> None:
        b, d = params.bearing, params.ball_defect
        args = (b.pitch_diameter, b.ball_diameter, d.length, d.edge_radius)
        # meeting j: even on the outer race (phi = 2 pi k), odd on the inner (phi = pi + ...)
        self.geometries = (defect_geometry(BALL_OUTER, *args), defect_geometry(BALL_INNER, *args))
        self.ball_radius = radii(b.pitch_diameter, b.ball_diameter)[0]
        self.mass = ball_mass(params)
        self.kn_edges = kn_edges
        self.stiffness = (kn, kn)  # the 'unloaded' reading's: the track's K_n in the defect
        self.reading = params.contact.impact_load
        self.ratio = (b.pitch_diameter + b.ball_diameter) / b.ball_diameter
        self.spin_speed = self.ratio * kin.cage_speed
        self.ball = d.ball - 1
        track = Track(-math.radians(d.angle_deg), math.pi, self.ratio, 0.0, self.geometries,
                      (kn, kn))
        super().__init__(b.n_balls, ball_force, [track])
        # the spin axis' wander: the defect meets the races while the sine of its latitude
        # from the rolling equator is within its half-length on the ball's radius
        self.seed = d.seed
        self.track_half = min(1.0, 0.5 * d.length / (0.5 * b.ball_diameter))
        self._clock = sweep_clock(d.axis_sweep, d.seed) if d.axis_sweep > 0.0 else None
        # rough rolling: white noise of density d.roughness at the most loaded position
        # under F_r; a roughness between ball and race makes a force through the contact's
        # stiffness dQ/d(delta) = 1.5 K^(2/3) Q^(1/3), so its amplitude goes as the cube root
        # of the ball's load, 0 where the ball is unloaded: the load the impacts meet
        # (Strike, set by physics.derived), tabulated once when first used (_rough_table)
        self.noise_rms = d.roughness * math.sqrt(0.5 / params.dt)
        self._noise_block: tuple[int, np.ndarray] | None = None
        self._table: tuple | None = None
        self._every = max(1, int(round(TURN_NODE_TIME / params.dt)))

    def latitude(self, t: float) -> float:
        """Sine of the defect's latitude from the rolling equator at time ``t`` (s), 0 with
        a fixed axis: the axis carries the defect across the ball and back at a steady rate
        that changes from one sweep to the next (:class:`SweepClock`), so the sine is
        uniform on [-1, 1] over a sweep (a point at random on the sphere) and a function of
        the time alone."""
        if self._clock is None:
            return 0.0
        k, f = self._clock.at(t)
        return 1.0 - 2.0 * f if k % 2 == 0 else 2.0 * f - 1.0

    def meets(self, t: float) -> bool:
        return self._clock is None or abs(self.latitude(t)) <= self.track_half

    def _rough_table(self) -> tuple:
        """The rough rolling's load factor, cbrt(Q / Q_top) with Q_top the most loaded
        position's under F_r, over the ball's angle from the resultant's line (columns)
        and the resultant's magnitude (rows: F_r twice when constant; when the load turns
        with the shaft, Strike.varies, TURN_LOAD_GRID intervals from its least to its
        largest over a shaft turn). Returns (table, l0, dl, turning): ``turning`` the
        resultant's magnitude and unwrapped angle at TURN_GRID + 1 shaft angles 0 .. 2 pi."""
        if self._table is not None:
            return self._table
        grid = np.linspace(-math.pi, math.pi, LOAD_GRID + 1)
        force, strike = self.ball_force, self.strike  # a physics.derived.BallLoad
        under_fr = force.grid(grid, [force.k.radial_load], self.ball)
        top = float(under_fr.max())
        if strike is None or not strike.varies:
            # rows alike: the magnitude read is 0, row 0
            turning, l0, dl = np.zeros((2, TURN_GRID + 1)), 0.0, 1.0
            table = np.vstack([under_fr, under_fr])
        else:
            total = strike.resultant(np.linspace(0.0, 2.0 * math.pi, TURN_GRID + 1))
            turning = np.ascontiguousarray([np.abs(total), np.unwrap(np.angle(total))])
            l0, l1 = float(turning[0].min()), float(turning[0].max())
            dl = (l1 - l0) / TURN_LOAD_GRID
            table = force.grid(grid, np.linspace(l0, l1, TURN_LOAD_GRID + 1), self.ball)
        table = np.cbrt(table / top) if top > 0.0 else table
        self._table = (table, l0, dl if dl > 0.0 else 1.0, turning)
        return self._table

    def add_housing_noise(self, schedule, n0: int, n: int, a_h: np.ndarray) -> None:
        if self.noise_rms <= 0.0 or n <= 0:
            return
        table, l0, dl, turning = self._rough_table()
        e = self._every
        _add_rough(schedule.phase(n0 // e * e, ((n0 + n - 1) // e + 1) * e), n0,
                   self.ball * self.spacing, table, l0, dl, turning, e, self.noise_rms,
                   self._normals(n0, n), a_h)

    def warm(self) -> None:
        super().warm()
        if self.noise_rms > 0.0:
            still = CageSchedule(dt=1.0, n_ref=0, psi_ref=0.0, omega_c=0.0).phase()
            table, _, _, turning = self._rough_table()
            _add_rough(still, 0, 0.0, table, 0.0, 1.0, turning, 1, 0.0, np.zeros(0),
                       np.zeros(0))
            NormalStream(0).normal(0)

    def _normals(self, n0: int, n: int) -> np.ndarray:
        """Standard normal values of steps n0 .. n0 + n - 1, drawn by blocks of absolute
        steps (each block its own stream, seeded by its index: physics/noise.py)."""
        out = np.empty(n)
        i = 0
        while i < n:
            b, r = divmod(n0 + i, NOISE_BLOCK)
            if self._noise_block is None or self._noise_block[0] != b:
                self._noise_block = (b, NormalStream(self.seed, 19, b).normal(NOISE_BLOCK))
            m = min(n - i, NOISE_BLOCK - r)
            out[i:i + m] = self._noise_block[1][r:r + m]
            i += m
        return out

    @property
    def crossing_time(self) -> float:
        if self.spin_speed <= 0.0:
            return 0.0
        return max(g.theta_d for g in self.geometries) / 2.0 / self.spin_speed

    def ball_of(self, j: np.ndarray) -> np.ndarray:
        return np.full(j.shape, self.ball, dtype=np.int64)

    def meeting(self, j: int, f_co: float, rate: float) -> Impact:
        g = self.geometries[j % 2]
        return impact(f_co, self.mass, self.ball_radius, self.ball_radius,
                      rate * self.ball_radius, rate, g, self.kn_edges[j % 2],
                      reading=self.reading, stiffness=self.stiffness)

    def projection(self, j: int, ball_angle: float) -> float:
        return self.project(ball_angle)


__all__ = ["BallDefect"]
