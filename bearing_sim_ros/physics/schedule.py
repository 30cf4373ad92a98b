"""The timeline of the rotating parts: the cage and shaft angles at every step, and when a
ball reaches a given angle.

One place for the phases (the simulator, the kernels, the impact schedules and the outputs
all read them from here). Step n starts at t = n dt; from the reference step n_ref (the
start, or the last parameter change) with m = n - n_ref:

    psi(n)   = psi_ref + omega_c dt m + alpha_c dt^2 m^2 / 2 + omega_c dt sigma (U(n) - U(n_ref))
    theta(n) = theta_ref + omega_s dt m + alpha_s dt^2 m^2 / 2

psi is the cage angle (ball i, 0-based, sits at psi + i phi_s, Sec. 3.1), theta the shaft's;
alpha is the angular acceleration of a speed ramp (0 otherwise), sigma the cage slip
(``slip.std``) and U a seeded random clock (:class:`SlipClock`): the cage speed is
omega_c (1 + sigma xi_k), xi_k ~ N(0, 1) constant over each knot of ``slip.correlation_time``.
Everything is computed from integer step counts, so any chunking gives the same angles bit
for bit; with no ramp and no slip the formula is the linear one of before, operation for
operation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from functools import cached_property

import numpy as np
from numba import njit

from .kernels.types import Phase

#: knots of the slip clock drawn per block (each block from its own seed sequence)
SLIP_BLOCK = 4096
#: largest |xi| of the slip clock: keeps the cage turning forwards (sigma <= 0.1)
SLIP_CLIP = 4.0


@njit(cache=True)
def _slip_u_at(cum, xi, knot_steps, knot0, s):
    """The slip clock U (steps) at absolute step position ``s`` (a float), from the knots
    knot0.. of ``cum`` and ``xi``."""
    k = int(math.floor(s / knot_steps))
    i = k - knot0
    return cum[i] + xi[i] * (s - k * knot_steps)


@njit(cache=True)
def _slip_u(ph, s):
    """The slip clock U (steps) at absolute step position ``s`` (a float)."""
    return _slip_u_at(ph.cum, ph.xi, ph.knot_steps, ph.knot0, s)


@njit(cache=True)
def cage_angle_of(psi_ref, w_dt, n_ref, w_acc, slip, u_ref, knot_steps, knot0, cum, xi, n):
    """Cage angle (rad) at the start of absolute step ``n`` (compiled), from a Phase's
    fields: a loop takes them out of the tuple once (numba counts a reference at every read
    of a tuple's array field, 40-50 ns of an explicit step with slip)."""
    psi = psi_ref + w_dt * (n - n_ref)
    if w_acc != 0.0:
        m = n - n_ref
        psi += 0.5 * w_acc * m * m
    if slip != 0.0:
        psi += w_dt * slip * (_slip_u_at(cum, xi, knot_steps, knot0, float(n)) - u_ref)
    return psi


@njit(cache=True)
def half_step_angle(ph, h):
    """Cage angle (rad) at absolute half step ``h`` (t = h dt / 2), the RK4 stage times."""
    psi = ph.psi_ref + (0.5 * ph.w_dt) * (h - 2 * ph.n_ref)
    if ph.w_acc != 0.0:
        m = 0.5 * (h - 2 * ph.n_ref)
        psi += 0.5 * ph.w_acc * m * m
    if ph.slip != 0.0:
        psi += ph.w_dt * ph.slip * (_slip_u(ph, 0.5 * h) - ph.u_ref)
    return psi


@njit(cache=True)
def shaft_angle_of(th_ref, ws_dt, ws_acc, n_ref, s):
    """Shaft angle (rad) at absolute step position ``s`` from a Phase's fields (a loop that
    calls it at every step passes these, not the tuple: see :func:`cage_angle_of`)."""
    m = s - n_ref
    return th_ref + ws_dt * m + 0.5 * ws_acc * m * m


@njit(cache=True)
def shaft_angle(ph, s):
    """Shaft angle (rad) at absolute step position ``s`` (a float: n, or n + 1/2)."""
    return shaft_angle_of(ph.th_ref, ph.ws_dt, ph.ws_acc, ph.n_ref, s)


class SlipClock:
    """U(s) in steps: knots every ``knot_steps`` steps, U(k K) = K sum_{j<k} xi_j, linear in
    between; xi_j standard normal (clipped at +-SLIP_CLIP) from block j // SLIP_BLOCK of the
    seed. A pure function of the step and the seed: any chunking, the same clock."""

    def __init__(self, seed: int, knot_steps: int) -> None:
        self.seed, self.knot_steps = int(seed), max(1, int(knot_steps))
        self._xi = np.zeros(0)
        self._cum = np.zeros(1)

    def _extend(self, k_max: int) -> None:
        while self._xi.size <= k_max:
            block = self._xi.size // SLIP_BLOCK
            rng = np.random.Generator(np.random.PCG64([self.seed, block]))
            xi = np.clip(rng.standard_normal(SLIP_BLOCK), -SLIP_CLIP, SLIP_CLIP)
            cum = self._cum[-1] + self.knot_steps * np.cumsum(xi)
            self._xi = np.concatenate([self._xi, xi])
            self._cum = np.concatenate([self._cum, cum])

    def value(self, s) -> np.ndarray:
        """U at step positions ``s`` (float array or number)."""
        s = np.asarray(s, dtype=np.float64)
        k = np.floor(s / self.knot_steps).astype(np.int64)
        self._extend(int(k.max(initial=0)) + 1)
        return self._cum[k] + self._xi[k] * (s - k * self.knot_steps)

    def knots(self, n_a: int, n_b: int) -> tuple[int, np.ndarray, np.ndarray]:
        """(first knot, U at each knot start, xi of each knot) covering steps [n_a, n_b]."""
        k0, k1 = n_a // self.knot_steps, n_b // self.knot_steps + 1
        self._extend(k1 + 1)
        return k0, self._cum[k0:k1 + 1].copy(), self._xi[k0:k1 + 1].copy()

    def slope(self, s: float) -> float:
        k = int(math.floor(s / self.knot_steps))
        self._extend(k + 1)
        return float(self._xi[k])


@njit(cache=True)
def _pieces(angle, spacing, first, n_a, n_b, cage, shaft, n_ref, psi_ref, omega_c, theta_ref,
            omega_s, alpha_c, alpha_s, dt, dt2, slip, knot_steps, k0, cum, xi, u_ref):
    """CageSchedule._crossings_pieces compiled: the same operations in the same order as
    its numpy version had (angles_at, shaft_angles_at, SlipClock.value and slope read
    from the knots k0.. of ``cum``, ``xi``; ``slip`` 0: no clock), so the same values. The
    pieces start at ``first`` and at every knot after it."""
    if slip != 0.0:
        k = knot_steps
        e0 = (first // k + 1) * k
        n_mid = max(0, (n_b - e0 + k - 1) // k) if n_b > e0 else 0
        edges = np.empty(n_mid + 2)
        edges[0] = float(first)
        for q in range(n_mid):
            edges[1 + q] = float(e0 + q * k)
        edges[n_mid + 1] = float(max(n_b, edges[n_mid] + 1))
    else:
        edges = np.empty(2)
        edges[0] = float(first)
        edges[1] = float(max(n_b, edges[0] + 1))
    ne = edges.shape[0]
    lv = np.empty(ne)
    w = omega_c * dt
    a2 = 0.5 * alpha_c * dt2
    sw = omega_c * dt * slip
    ws = omega_s * dt
    b2 = 0.5 * alpha_s * dt2
    for q in range(ne):
        s = edges[q]
        m = s - n_ref
        psi = psi_ref + w * m
        if alpha_c != 0.0:
            psi = psi + a2 * m * m
        if slip != 0.0:
            psi = psi + sw * (_slip_u_at(cum, xi, knot_steps, k0, s) - u_ref)
        th = theta_ref + ws * m + b2 * m * m
        lv[q] = cage * psi + shaft * th
    cap = 0
    for q in range(ne - 1):
        if lv[q + 1] > lv[q]:
            cap += max(0, math.ceil((lv[q + 1] - angle) / spacing)
                       - math.ceil((lv[q] - angle) / spacing))
    js = np.empty(cap, dtype=np.int64)
    ts = np.empty(cap)
    count = 0
    lo, hi = n_a * dt, n_b * dt
    for q in range(ne - 1):
        s0, s1, l0, l1 = edges[q], edges[q + 1], lv[q], lv[q + 1]
        if not l1 > l0:
            continue
        j0 = math.ceil((l0 - angle) / spacing)
        j1 = math.ceil((l1 - angle) / spacing) - 1
        if j1 < j0:
            continue
        m0 = s0 - n_ref
        slope = omega_c * dt + alpha_c * dt * dt * m0
        if slip != 0.0:
            slope += omega_c * dt * slip * xi[np.int64(math.floor(s0 / knot_steps)) - k0]
        d = cage * slope + shaft * (omega_s * dt + alpha_s * dt * dt * m0)
        e = cage * alpha_c * dt * dt + shaft * alpha_s * dt * dt
        for j in range(j0, j1 + 1):
            delta = angle + j * spacing - l0
            disc = math.sqrt(max(d * d + 2.0 * e * delta, 0.0))
            den = d + disc if d + disc > 0.0 else math.inf
            x = 2.0 * delta / den
            tj = (s0 + min(max(x, 0.0), s1 - s0)) * dt
            if lo <= tj < hi:
                js[count] = j
                ts[count] = tj
                count += 1
    return js[:count], ts[:count]


_NO_KNOTS = np.zeros(2)


@dataclass(frozen=True)
class CageSchedule:
    """The cage and shaft angles of a run from its reference step on."""

    dt: float
    n_ref: int
    psi_ref: float
    omega_c: float              # cage speed (rad/s) at n_ref
    theta_ref: float = 0.0      # shaft angle at n_ref (rad)
    omega_s: float = 0.0        # shaft speed (rad/s) at n_ref
    alpha_c: float = 0.0        # cage angular acceleration (rad/s^2) of a ramp
    alpha_s: float = 0.0        # shaft angular acceleration (rad/s^2)
    slip: float = 0.0           # sigma of the cage speed
    clock: SlipClock | None = field(default=None, compare=False)

    @cached_property
    def u_ref(self) -> float:
        """The slip clock at the reference step (a pure function of the frozen fields and
        the clock's seed: computed once per schedule)."""
        return float(self.clock.value(float(self.n_ref))) if self.slipping else 0.0

    @property
    def slipping(self) -> bool:
        return self.slip != 0.0 and self.clock is not None

    def phase(self, n_a: int | None = None, n_b: int | None = None) -> Phase:
        """The compiled kernels' view of steps [n_a, n_b] (the knots of the slip clock there)."""
        dt = self.dt
        if self.slipping:
            n_a = self.n_ref if n_a is None else n_a
            k0, cum, xi = self.clock.knots(n_a, n_b if n_b is not None else n_a)
            knots = (self.clock.knot_steps, k0, self.u_ref, cum, xi)
        else:
            knots = (1, 0, 0.0, _NO_KNOTS, _NO_KNOTS)
        return Phase(dt, self.n_ref, self.psi_ref, self.omega_c * dt,
                     self.alpha_c * dt * dt, self.slip if self.slipping else 0.0, *knots,
                     self.theta_ref, self.omega_s * dt, self.alpha_s * dt * dt)

    def angle(self, n: int) -> float:
        """Cage angle (rad) at the start of step ``n``."""
        return float(self.angles_at(np.array([float(n)]))[0]) if (
            self.alpha_c or self.slipping) else (
            self.psi_ref + self.omega_c * self.dt * (n - self.n_ref))

    def angles_at(self, s: np.ndarray) -> np.ndarray:
        """Cage angle at step positions ``s`` (floats)."""
        m = s - self.n_ref
        out = self.psi_ref + self.omega_c * self.dt * m
        if self.alpha_c:
            out = out + 0.5 * self.alpha_c * self.dt ** 2 * m * m
        if self.slipping:
            out = out + self.omega_c * self.dt * self.slip * (self.clock.value(s) - self.u_ref)
        return out

    def shaft_angles_at(self, s: np.ndarray) -> np.ndarray:
        m = s - self.n_ref
        return self.theta_ref + self.omega_s * self.dt * m + 0.5 * self.alpha_s * (
            self.dt ** 2) * m * m

    def angles(self, n0: int, count: int) -> np.ndarray:
        """Cage angle at the start of steps n0 .. n0 + count - 1 (unwrapped)."""
        if self.alpha_c or self.slipping:
            return self.angles_at(np.arange(n0, n0 + count, dtype=np.float64))
        out = np.arange(n0 - self.n_ref, n0 - self.n_ref + count, dtype=np.float64)
        out *= self.omega_c * self.dt  # in place: psi_ref + omega_c dt (n - n_ref)
        out += self.psi_ref
        return out

    def cage_speed(self, n: int) -> float:
        """Cage speed (rad/s) at step n without the slip (the ramp's value)."""
        return self.omega_c + self.alpha_c * self.dt * (n - self.n_ref)

    def shaft_speed(self, n: int) -> float:
        return self.omega_s + self.alpha_s * self.dt * (n - self.n_ref)

    def rebased(self, n: int, omega_c: float, omega_s: float | None = None,
                alpha_c: float = 0.0, alpha_s: float = 0.0, slip: float | None = None,
                clock: SlipClock | None = None) -> "CageSchedule":
        """The schedule from step ``n`` on at new speeds, accelerations or slip (a parameter
        change): the angles continue from where they are."""
        theta = float(self.shaft_angles_at(np.array([float(n)]))[0])
        return replace(self, n_ref=n, psi_ref=self.angle(n), omega_c=omega_c,
                       theta_ref=theta, omega_s=self.omega_s if omega_s is None else omega_s,
                       alpha_c=alpha_c, alpha_s=alpha_s,
                       slip=self.slip if slip is None else slip,
                       clock=self.clock if clock is None else clock)

    def crossings(self, angle: float, spacing: float, n_a: int, n_b: int,
                  cage: float = 1.0, shaft: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
        """(j, t) of every crossing of ``angle + j spacing`` by L = cage psi + shaft theta
        (increasing) whose instant t (s) lies in [n_a dt, n_b dt): the balls reaching a
        fixed place (cage = 1), a place on the inner race (cage = -1, shaft = 1), a place
        on a spinning ball (cage = its spin ratio). None while L stands still."""
        rate = cage * self.omega_c + shaft * self.omega_s
        if not (self.alpha_c or self.alpha_s or self.slipping):
            if rate <= 0.0:
                return np.zeros(0, dtype=np.int64), np.zeros(0)
            l_ref = cage * self.psi_ref + shaft * self.theta_ref
            psi_a = l_ref + rate * self.dt * (n_a - self.n_ref)
            psi_b = l_ref + rate * self.dt * (n_b - self.n_ref)
            j0 = math.ceil((psi_a - angle) / spacing) - 1
            j1 = math.floor((psi_b - angle) / spacing) + 1
            js = np.arange(j0, j1 + 1)
            t = self.n_ref * self.dt + (angle + js * spacing - l_ref) / rate
            keep = (t >= n_a * self.dt) & (t < n_b * self.dt)
            return js[keep], t[keep]
        return self._crossings_pieces(angle, spacing, n_a, n_b, cage, shaft)

    @staticmethod
    def warm() -> None:
        """Load the compiled crossings (numba reads them from its cache at the first call)
        by solving none."""
        _pieces(0.0, 1.0, 0, 0, 0, 1.0, 0.0, 0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 0.0, 1,
                0, _NO_KNOTS, _NO_KNOTS, 0.0)

    def _crossings_pieces(self, angle, spacing, n_a, n_b, cage, shaft):
        """The general case: L is quadratic in time between the knots of the slip clock.
        Pieces start at absolute places (n_ref, the knots), never at n_a: the roots do not
        depend on the range asked (compiled: :func:`_pieces`)."""
        if self.slipping:
            k = self.clock.knot_steps
            first = max(self.n_ref, (n_a // k) * k)
            k0, cum, xi = self.clock.knots(min(n_a, first), max(n_b, first + 1))
            slip, u_ref = float(self.slip), self.u_ref
        else:  # one piece from the reference step
            first, k, k0, cum, xi, slip, u_ref = self.n_ref, 1, 0, _NO_KNOTS, _NO_KNOTS, 0.0, 0.0
        return _pieces(float(angle), float(spacing), int(first), int(n_a), int(n_b), float(cage),
                       float(shaft), int(self.n_ref), float(self.psi_ref), float(self.omega_c),
                       float(self.theta_ref), float(self.omega_s), float(self.alpha_c),
                       float(self.alpha_s), float(self.dt), float(self.dt ** 2), slip, int(k),
                       int(k0), cum, xi, float(u_ref))
