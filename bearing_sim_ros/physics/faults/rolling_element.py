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
from ..kernels.linear_map import block_angles
from ..kinematics import Kinematics
from ..noise import NormalStream
from ..parameters import ball_mass
from ..schedule import CageSchedule
from .base import BallForce
from .impact import Impact, impact
from .moving import MovingDefect, Track

#: points of the ball's load around the bearing (rough rolling's modulation)
LOAD_GRID = 180
#: steps per block of the rough rolling's noise (each block seeded by its index)
NOISE_BLOCK = 1 << 16
#: sweeps of a wandering spin axis per block (each block seeded by its index)
SWEEP_BLOCK = 1024


#: steps whose ball angles :func:`_add_rough` computes at a time
ROUGH_BLOCK = 1024


@njit(cache=True, nogil=True)
def _add_rough(ph, n0, offset, load, rms, noise, a_h):
    """a_h[i] += noise[i] times rms times the load factor (linear on the grid of LOAD_GRID
    intervals over -pi .. pi) at step n0 + i's ball angle, cage angle + ``offset`` wrapped
    to -pi .. pi. The cage angles are block_angles', ROUGH_BLOCK steps at a time (the same
    values as for the whole run at once: the steps are counted in floats of integers)."""
    g = load.shape[0] - 1
    turn = 1.0 / (2.0 * math.pi)
    angs = np.empty(ROUGH_BLOCK)
    ramp = np.arange(ROUGH_BLOCK).astype(np.float64)
    n = a_h.shape[0]
    b = 0
    while b < n:
        nb = min(ROUGH_BLOCK, n - b)
        block_angles(ph, n0 + b, nb, angs, ramp)
        for q in range(nb):
            f = (angs[q] + offset + math.pi) * turn
            u = (f - math.floor(f)) * g
            j = min(int(u), g - 1)
            w = u - j
            a_h[b + q] += noise[b + q] * (rms * (load[j] + w * (load[j + 1] - load[j])))
        b += nb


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
        # rough rolling: white noise of density d.roughness at the most loaded position; a
        # roughness between ball and race makes a force through the contact's stiffness
        # dQ/d(delta) = 1.5 K^(2/3) Q^(1/3), so its amplitude goes as the cube root of the
        # ball's load around the bearing (tabulated once), 0 where the ball is unloaded
        self.noise_rms = d.roughness * math.sqrt(0.5 / params.dt)
        self._noise_block: tuple[int, np.ndarray] | None = None
        if self.noise_rms > 0.0:
            grid = np.linspace(-math.pi, math.pi, LOAD_GRID + 1)
            q = np.array([ball_force(float(a), self.ball) for a in grid])
            top = float(q.max())
            self._load_grid = (grid, np.cbrt(q / top) if top > 0.0 else q)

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

    def add_housing_noise(self, schedule, n0: int, n: int, a_h: np.ndarray) -> None:
        if self.noise_rms <= 0.0 or n <= 0:
            return
        _add_rough(schedule.phase(n0, n0 + n), n0, self.ball * self.spacing,
                   self._load_grid[1], self.noise_rms, self._normals(n0, n), a_h)

    def warm(self) -> None:
        super().warm()
        if self.noise_rms > 0.0:
            still = CageSchedule(dt=1.0, n_ref=0, psi_ref=0.0, omega_c=0.0).phase()
            _add_rough(still, 0, 0.0, self._load_grid[1], 0.0, np.zeros(0), np.zeros(0))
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
