"""What changes inside a run without a new command: speed and load ramps (``ramp.*``) and
defect growth (``growth.*``), as pure functions of the absolute step.

A commanded speed s* reached from s_0 at step n_0 at rate r follows s(n) = s_0 + sign r
(n - n_0) dt until it reaches s*; the load likewise. The simulator applies this on stairs:
the derived constants (film, damping, load distribution, impacts, tables) change at
absolute multiples of ``ramp.interval`` and at the ramp's end, each stair taking the value
at its middle, while the shaft and cage phases follow s(n) exactly (the schedule's
acceleration over each stair, physics/schedule.py). Defect lengths follow
L(t) = L_0 + rate t or L_0 exp(t / tau) from the last time they were set, on stairs of
``growth.interval``, up to ``growth.max_length`` or the largest length the model can
represent. Everything depends on step numbers only: any chunking gives the same run.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..errors import ParameterError
from .kinematics import Kinematics
from .parameters import ModelParameters

_NEVER = 1 << 62
#: the defect groups whose lengths grow
GROWING = ("defect", "inner_defect", "ball_defect")


@dataclass(frozen=True)
class _Ramp:
    n0: int
    start: float
    target: float
    rate: float  # per second, > 0 (0: no ramp)
    dt: float

    @property
    def end(self) -> int:
        if self.rate <= 0.0 or self.start == self.target:
            return self.n0
        return self.n0 + int(math.ceil(abs(self.target - self.start) / (self.rate * self.dt)))

    def value(self, n: int) -> float:
        if n >= self.end:
            return self.target
        step = self.rate * self.dt * (n - self.n0)
        return self.start + step if self.target > self.start else self.start - step


class Evolution:
    """The parameters in force at every step of a run from ``params`` (the target)."""

    def __init__(self, params: ModelParameters, dt: float, n: int = 0,
                 speed: float | None = None, load: float | None = None,
                 growth_origin: int = 0) -> None:
        self.target, self.dt = params, dt
        r = params.ramp
        self.speed = _Ramp(n, params.speed_rpm if speed is None else speed, params.speed_rpm,
                           r.speed_rate, dt)
        self.load = _Ramp(n, params.radial_load if load is None else load, params.radial_load,
                          r.load_rate, dt)
        self.stair = max(1, int(round(r.interval / dt)))
        g = params.growth
        self.growth_origin = growth_origin
        self.growing = g.law != "none" and any(getattr(params, k).enabled for k in GROWING)
        self.growth_stair = max(1, int(round(g.interval / dt)))
        self._limits = self._growth_limits() if self.growing else {}
        self.applied = n

    # -- the run's course ------------------------------------------------------
    def _ramp_end(self) -> int:
        return max(self.speed.end, self.load.end)

    def next_after(self, n: int) -> int:
        """The first step > n at which the constants in force change (a stair)."""
        out = _NEVER
        end = self._ramp_end()
        if n < end:
            out = min(end, (n // self.stair + 1) * self.stair)
            for e in (self.speed.end, self.load.end):
                if n < e:
                    out = min(out, e)
        if self.growing:
            out = min(out, (n // self.growth_stair + 1) * self.growth_stair)
        return out

    def due(self, n: int) -> bool:
        """Whether step n starts a stair not yet applied."""
        if n <= self.applied:
            return False
        ramp = n <= self._ramp_end() and (n % self.stair == 0 or n in (self.speed.end,
                                                                        self.load.end))
        return ramp or (self.growing and n % self.growth_stair == 0)

    def in_force(self, n: int) -> ModelParameters:
        """The parameters of the stair that starts at step n (mid-stair speed and load)."""
        self.applied = max(self.applied, n)
        b = self.next_after(n)
        updates: dict[str, float] = {}
        for name, ramp in (("speed_rpm", self.speed), ("radial_load", self.load)):
            if n < ramp.end:
                updates[name] = 0.5 * (ramp.value(n) + ramp.value(min(b, ramp.end)))
        if self.growing:
            updates.update(self.lengths(n))
        return self.target.with_updates(updates) if updates else self.target

    def speeds(self, n: int, kin: Kinematics) -> tuple[float, float, float, float]:
        """(omega_c, omega_s, alpha_c, alpha_s) from step n to the next stair: the ramp's
        speed at n and the acceleration that reaches its speed at the stair's end."""
        if n >= self.speed.end:
            return kin.cage_speed, 2.0 * math.pi * kin.shaft_hz, 0.0, 0.0
        b = self.next_after(n)
        s_a, s_b = self.speed.value(n), self.speed.value(b)
        p = self.target.bearing
        cage = 0.5 * (1.0 - p.ball_diameter / p.pitch_diameter)  # omega_c / omega_s
        w_s = 2.0 * math.pi * s_a / 60.0
        a_s = 2.0 * math.pi * (s_b - s_a) / 60.0 / ((b - n) * self.dt)
        return cage * w_s, w_s, cage * a_s, a_s

    # -- growth ----------------------------------------------------------------
    def lengths(self, n: int) -> dict[str, float]:
        g = self.target.growth
        t = (n - self.growth_origin) * self.dt
        out = {}
        for group, limit in self._limits.items():
            l0 = getattr(self.target, group).length
            grown = l0 + g.rate * t if g.law == "linear" else l0 * math.exp(
                min(t / g.time_constant, 700.0))
            out[f"{group}.length"] = min(grown, limit)
        return out

    def _growth_limits(self) -> dict[str, float]:
        """The largest length each enabled defect may grow to: growth.max_length, or less
        where the model stops representing it (Eq. 1, one ball at a time, Eq. 3)."""
        out = {}
        for group in GROWING:
            d = getattr(self.target, group)
            if not d.enabled:
                continue
            lo, hi = d.length, max(d.length, self.target.growth.max_length)
            if self._valid(group, hi):
                out[group] = hi
                continue
            for _ in range(40):
                mid = 0.5 * (lo + hi)
                lo, hi = (mid, hi) if self._valid(group, mid) else (lo, mid)
            out[group] = lo
        return out

    def _valid(self, group: str, length: float) -> bool:
        try:
            self.target.with_updates({f"{group}.length": length})
        except ParameterError:
            return False
        return True

    # -- a new command -----------------------------------------------------------
    def retarget(self, new: ModelParameters, n: int) -> "Evolution":
        """The course from step n on after the parameters were set to ``new``: a ramp
        starts from the present speed and load; growth restarts where a length was set."""
        speed = self.speed.value(n) if new.ramp.speed_rate > 0.0 else None
        load = self.load.value(n) if new.ramp.load_rate > 0.0 else None
        origin = self.growth_origin
        if any(getattr(new, k).length != getattr(self.target, k).length
               or getattr(new, k).enabled != getattr(self.target, k).enabled for k in GROWING) \
                or new.growth != self.target.growth:
            origin = n
        return Evolution(new, self.dt, n, speed, load, origin)


__all__ = ["Evolution", "GROWING"]
