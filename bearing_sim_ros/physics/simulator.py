"""Stateful, chunked simulator of the 2-DOF bearing model (paper Sec. 2-3, Fig. 8).

    sim = Simulator(ModelParameters())
    chunk = sim.advance(0.05)          # 50 ms of signal at the internal rate 1/dt
    sim.update({"radial_load": 500.0}) # takes effect at the next chunk, no state jump

Chunks concatenate exactly: any split of the same run gives identical samples.
"""

from __future__ import annotations

import math
from collections import OrderedDict
from dataclasses import dataclass, field
from typing import Any, Mapping

import numpy as np

from ..errors import ParameterError
from .kernels import (MAP_COLUMNS, build_map, build_table, integrate_direct, integrate_map,
                      quasi_static)
from .model import Model, derive
from .parameters import ModelParameters

#: table grid points per ball spacing: one per half time step, within these bounds
MIN_GRID, MAX_GRID = 4096, 1 << 20


@dataclass(frozen=True)
class ImpactEvents:
    """Impacts of balls on the trailing edge whose contact starts in a chunk."""

    t: np.ndarray            # start of the contact: ball at the defect centre (s)
    ball: np.ndarray         # ball number, 1..Z (paper numbering)
    force: np.ndarray        # F_imp (N)
    x_cmax: np.ndarray       # maximum compression (m)
    velocity: np.ndarray     # striking velocity v_0 (m/s)
    duration: np.ndarray     # length of the force pulse (s)

    def __len__(self) -> int:
        return int(self.t.shape[0])

    @staticmethod
    def empty() -> "ImpactEvents":
        z = np.zeros(0)
        return ImpactEvents(z, np.zeros(0, dtype=np.int64), z, z, z, z)

    @staticmethod
    def concatenate(events: list["ImpactEvents"]) -> "ImpactEvents":
        if not events:
            return ImpactEvents.empty()
        return ImpactEvents(*(np.concatenate([getattr(e, f) for e in events])
                              for f in ("t", "ball", "force", "x_cmax", "velocity", "duration")))


@dataclass(frozen=True)
class Chunk:
    """Output of one call: every array has one row per RK4 step."""

    t0: float                 # time of the first step (s)
    dt: float                 # step (s)
    step0: int                # absolute index of the first step
    housing_accel: np.ndarray  # m/s^2
    shaft_accel: np.ndarray
    n_lz: np.ndarray           # balls in the load zone (quasi-static, Eq. 22)
    cage_angle: np.ndarray     # rad, ball 1 from the load line, unwrapped
    impacts: ImpactEvents = field(default_factory=ImpactEvents.empty)
    # recorded only with Simulator(record="all"), else None:
    housing_disp: np.ndarray | None = None  # m, from the unloaded position
    shaft_disp: np.ndarray | None = None
    housing_vel: np.ndarray | None = None   # m/s
    shaft_vel: np.ndarray | None = None
    squeeze_damping: np.ndarray | None = None  # total C_e on the load line (N s/m)

    def __len__(self) -> int:
        return int(self.housing_accel.shape[0])

    @property
    def t(self) -> np.ndarray:
        return (self.step0 + np.arange(len(self))) * self.dt

    @staticmethod
    def concatenate(chunks: list["Chunk"]) -> "Chunk":
        first = chunks[0]
        arrays = {f: None if getattr(first, f) is None
                  else np.concatenate([getattr(c, f) for c in chunks]) for f in ARRAYS}
        return Chunk(first.t0, first.dt, first.step0, **arrays,
                     impacts=ImpactEvents.concatenate([c.impacts for c in chunks]))


#: per-step arrays of a Chunk, in output order
ARRAYS = ("housing_accel", "shaft_accel", "n_lz", "cage_angle", "housing_disp", "shaft_disp",
          "housing_vel", "shaft_vel", "squeeze_damping")


class Simulator:
    """The bearing model, advanced chunk by chunk.

    ``method='table'`` (default) takes the quasi-static coefficients from a table
    over one ball spacing, built once per parameter set, and applies each RK4 step as
    its tabulated linear map; ``method='direct'`` solves Eq. 22 at every RK4 stage
    (the reference, about 30x slower).
    ``record='accel'`` leaves out displacements, velocities and damping.
    """

    def __init__(self, params: ModelParameters | None = None, *, method: str = "table",
                 record: str = "all") -> None:
        if method not in ("table", "direct"):
            raise ParameterError("method", method, "'table' or 'direct'")
        if record not in ("all", "accel"):
            raise ParameterError("record", record, "'all' or 'accel'")
        self._method = method
        self._full = record == "all"
        self._tables: OrderedDict[tuple, tuple] = OrderedDict()
        self._params = params or ModelParameters()
        self._dt = self._params.dt
        self.reset()

    # -- state --------------------------------------------------------------
    def reset(self) -> None:
        """Back to t = 0, ball 1 on the load line, at quasi-static equilibrium."""
        self._set_model(self._params)
        self._step = 0
        self._n_ref, self._psi_ref = 0, 0.0
        self._pending = _Pulses.empty()
        xq = self._coefficients_at(0.0)
        xs = -self._params.radial_load / self._params.structure.shaft_stiffness
        self._state = np.array([xs, 0.0, xs - xq, 0.0, xq])

    @property
    def params(self) -> ModelParameters:
        return self._params

    @property
    def model(self) -> Model:
        return self._model

    @property
    def dt(self) -> float:
        return self._dt

    @property
    def step_index(self) -> int:
        """Absolute index of the next step to compute."""
        return self._step

    @property
    def time(self) -> float:
        return self._step * self._dt

    @property
    def cage_angle(self) -> float:
        return self._psi_ref + self._model.kin.cage_speed * self._dt * (self._step - self._n_ref)

    @property
    def state(self) -> np.ndarray:
        """[x_s, v_s, x_h, v_h] (m, m/s) at :attr:`time`."""
        return self._state[:4].copy()

    # -- parameters ---------------------------------------------------------
    def update(self, updates: Mapping[str, Any] | ModelParameters) -> None:
        """Change parameters from the next chunk on, keeping the mechanical state.

        Raises ParameterError (and changes nothing) if the result is invalid.
        ``dt`` cannot change without :meth:`reset`.
        """
        new = updates if isinstance(updates, ModelParameters) else self._params.with_updates(updates)
        if new.dt != self._dt:
            raise ParameterError("dt", new.dt, f"{self._dt:g} s (fixed while running; reset "
                                 "with a new Simulator to change it)")
        psi = self.cage_angle
        self._set_model(new)
        self._params = new
        self._n_ref, self._psi_ref = self._step, psi

    def _set_model(self, params: ModelParameters) -> None:
        model = derive(params)
        self._model = model
        self._table = self._table_for(model) if self._method == "table" else None

    def _table_for(self, model: Model) -> tuple:
        k = model.constants
        period = k.spacing / model.kin.cage_speed
        n_grid = int(min(MAX_GRID, max(MIN_GRID, math.ceil(period / (self._dt / 2.0)))))
        omega_dt = model.kin.cage_speed * self._dt
        key = (k, n_grid, omega_dt, model.structure)
        if key in self._tables:
            self._tables.move_to_end(key)
            return self._tables[key]
        table = np.empty((n_grid + 1, 4))
        build_table(k, n_grid, table)
        n_map = int(min(MAX_GRID, max(MIN_GRID // 2, math.ceil(period / self._dt))))
        mp = np.empty((n_map + 1, MAP_COLUMNS))
        build_map(k, model.structure, table, n_grid, n_map, omega_dt, self._dt, mp)
        self._tables[key] = (table, n_grid, mp, n_map)
        while len(self._tables) > 8:
            self._tables.popitem(last=False)
        return self._tables[key]

    def _coefficients_at(self, psi: float) -> float:
        n = self._model.constants.n_balls
        x, *_ = quasi_static(psi, self._model.constants, -1.0, np.empty(n), np.empty(n),
                             np.empty(n))
        return float(x)

    # -- stepping -----------------------------------------------------------
    def advance(self, duration: float) -> Chunk:
        """Simulate ``duration`` seconds (rounded to whole steps)."""
        if not (duration >= 0.0) or not math.isfinite(duration):
            raise ParameterError("duration", duration, "a finite number of seconds >= 0")
        return self.step(int(round(duration / self._dt)))

    def step(self, n_steps: int) -> Chunk:
        """Simulate ``n_steps`` RK4 steps and return them as a chunk."""
        if n_steps < 0:
            raise ParameterError("n_steps", n_steps, ">= 0")
        n0, dt, m = self._step, self._dt, self._model
        a_h, a_s, nlz = np.empty(n_steps), np.empty(n_steps), np.empty(n_steps, dtype=np.int8)
        k = n_steps if self._full else 0
        xs, vs, xh, vh, ce = (np.empty(k) for _ in range(5))
        new = self._new_impacts(n0, n0 + n_steps)
        pulses = _Pulses.concatenate(self._pending, new)
        if n_steps and self._table is not None:
            table, n_grid, mp, n_map = self._table
            integrate_map(self._state, n0, n_steps, dt, self._n_ref, self._psi_ref,
                          m.kin.cage_speed, m.structure, m.constants, table, n_grid, mp, n_map,
                          pulses.t0, pulses.duration, pulses.peak, self._full,
                          xs, vs, xh, vh, a_s, a_h, nlz, ce)
        elif n_steps:
            integrate_direct(self._state, n0, n_steps, dt, self._n_ref, self._psi_ref,
                             m.kin.cage_speed, m.structure, m.constants, np.zeros((2, 4)), 1,
                             pulses.t0, pulses.duration, pulses.peak, self._full,
                             xs, vs, xh, vh, a_s, a_h, nlz, ce)
        self._step = n0 + n_steps
        self._pending = pulses.still_active(self._step * dt)
        cage = np.arange(n0 - self._n_ref, n0 - self._n_ref + n_steps, dtype=np.float64)
        cage *= m.kin.cage_speed * dt  # in place: psi_ref + omega_c dt (n - n_ref)
        cage += self._psi_ref
        full = dict(housing_disp=xh, shaft_disp=xs, housing_vel=vh, shaft_vel=vs,
                    squeeze_damping=ce) if self._full else {}
        return Chunk(n0 * dt, dt, n0, housing_accel=a_h, shaft_accel=a_s, n_lz=nlz,
                     cage_angle=cage, impacts=new.events, **full)

    def _new_impacts(self, n_a: int, n_b: int) -> "_Pulses":
        """Balls reaching the defect centre in steps [n_a, n_b) (Sec. 3, Fig. 8)."""
        m = self._model
        imp = m.impact
        if imp is None or imp.force <= 0.0 or imp.contact_force <= 0.0 or n_b <= n_a:
            return _Pulses.empty()
        dt, w, phi = self._dt, m.kin.cage_speed, m.spacing
        psi_a = self._psi_ref + w * dt * (n_a - self._n_ref)
        psi_b = self._psi_ref + w * dt * (n_b - self._n_ref)
        alpha = m.defect_center
        j0 = math.ceil((psi_a - alpha) / phi) - 1
        j1 = math.floor((psi_b - alpha) / phi) + 1
        js = np.arange(j0, j1 + 1)
        t_ref = self._n_ref * dt
        t = t_ref + (alpha + js * phi - self._psi_ref) / w
        keep = (t >= n_a * dt) & (t < n_b * dt)
        js, t = js[keep], t[keep]
        z = m.params.bearing.n_balls
        ball = (-js) % z + 1
        k = len(t)
        events = ImpactEvents(t, ball.astype(np.int64), np.full(k, imp.force),
                              np.full(k, imp.x_cmax), np.full(k, imp.velocity),
                              np.full(k, imp.duration))
        return _Pulses(t, np.full(k, imp.duration), np.full(k, imp.force * m.impact_projection),
                       events)


@dataclass(frozen=True)
class _Pulses:
    """Impact force pulses handed to the kernel (start, duration, load-line peak)."""

    t0: np.ndarray
    duration: np.ndarray
    peak: np.ndarray
    events: ImpactEvents

    @staticmethod
    def empty() -> "_Pulses":
        z = np.zeros(0)
        return _Pulses(z, z, z, ImpactEvents.empty())

    @staticmethod
    def concatenate(a: "_Pulses", b: "_Pulses") -> "_Pulses":
        return _Pulses(np.concatenate([a.t0, b.t0]), np.concatenate([a.duration, b.duration]),
                       np.concatenate([a.peak, b.peak]), b.events)

    def still_active(self, t: float) -> "_Pulses":
        keep = self.t0 + self.duration > t
        return _Pulses(self.t0[keep], self.duration[keep], self.peak[keep], ImpactEvents.empty())
