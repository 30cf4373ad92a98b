"""The cage's timeline: its angle at every step and when a ball reaches a given angle.

One place for the cage phase (the simulator, the kernels, the impact schedule and the
outputs all read it from here). Step n starts at t = n dt; from the reference step n_ref
(the start, or the last parameter change) the cage angle is psi_ref + omega_c dt (n - n_ref),
computed from integer step counts so that any chunking gives the same angles bit for bit.
Ball i (0-based) sits at psi + i phi_s (Sec. 3.1).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from .kernels.types import Phase


@njit(cache=True)
def cage_angle(ph, n):
    """Cage angle (rad) at the start of absolute step ``n`` (compiled)."""
    return ph.psi_ref + ph.w_dt * (n - ph.n_ref)


@njit(cache=True)
def half_step_angle(ph, h):
    """Cage angle (rad) at absolute half step ``h`` (t = h dt / 2), the RK4 stage times."""
    return ph.psi_ref + (0.5 * ph.w_dt) * (h - 2 * ph.n_ref)


@dataclass(frozen=True)
class CageSchedule:
    """The cage angle of a run from its reference step on."""

    dt: float
    n_ref: int
    psi_ref: float
    omega_c: float          # cage speed (rad/s)

    @property
    def phase(self) -> Phase:
        return Phase(self.dt, self.n_ref, self.psi_ref, self.omega_c * self.dt)

    def angle(self, n: int) -> float:
        """Cage angle (rad) at the start of step ``n``."""
        return self.psi_ref + self.omega_c * self.dt * (n - self.n_ref)

    def angles(self, n0: int, count: int) -> np.ndarray:
        """Cage angle at the start of steps n0 .. n0 + count - 1 (unwrapped)."""
        out = np.arange(n0 - self.n_ref, n0 - self.n_ref + count, dtype=np.float64)
        out *= self.omega_c * self.dt  # in place: psi_ref + omega_c dt (n - n_ref)
        out += self.psi_ref
        return out

    def rebased(self, n: int, omega_c: float) -> "CageSchedule":
        """The schedule from step ``n`` on at a new cage speed (a parameter change): the
        angle continues from where it is."""
        return CageSchedule(self.dt, n, self.angle(n), omega_c)

    def crossings(self, angle: float, spacing: float, n_a: int, n_b: int
                  ) -> tuple[np.ndarray, np.ndarray]:
        """(j, t) of every crossing of ``angle + j spacing`` by the cage angle whose
        instant t (s) lies in [n_a dt, n_b dt): the balls reaching a fixed place (none while
        the cage stands still)."""
        if self.omega_c <= 0.0:
            return np.zeros(0, dtype=np.int64), np.zeros(0)
        psi_a = self.angle(n_a)
        psi_b = self.angle(n_b)
        j0 = math.ceil((psi_a - angle) / spacing) - 1
        j1 = math.floor((psi_b - angle) / spacing) + 1
        js = np.arange(j0, j1 + 1)
        t = self.n_ref * self.dt + (angle + js * spacing - self.psi_ref) / self.omega_c
        keep = (t >= n_a * self.dt) & (t < n_b * self.dt)
        return js[keep], t[keep]
