"""Stateful, chunked simulator of the bearing model (paper Sec. 2-3, Fig. 8).

    sim = Simulator(ModelParameters())
    chunk = sim.advance(0.05)          # 50 ms of signal at the internal rate 1/dt
    sim.update({"radial_load": 500.0}) # takes effect at the next chunk, no state jump

Chunks concatenate exactly: any split of the same run gives identical samples. A speed or
load change ramps at ``ramp.*`` when set (the phases continuously, the derived constants on
a staircase of ``ramp.interval``) and a defect grows by ``growth.*``: both change the
constants in force at absolute step boundaries inside a chunk (physics/evolution.py).
"""

from __future__ import annotations

import math
from collections import OrderedDict
from typing import Any, Mapping

import numpy as np

from ..errors import ParameterError
from .derived import DerivedConstants, derive
from .evolution import Evolution
from .faults.base import merge
from .faults.impact import warm as warm_impacts
from .formulations import DIRECT, EXPLICIT, LINEAR_MAP, MODULES
from .kernels.blocks import BlockFill, fill_rows
from .kernels.finite import sum_of_squares
from .kernels.linear_map import block_angles, build_map, integrate_map, shaft_angles
from .kernels.quasi_static import (
    SHIFT_LOADS,
    SHIFT_STRIDE,
    TABLE_BLOCK,
    build_shift_table,
    build_table,
    coefficients_at,
    fill_window_tables,
    shaft_force,
)
from .kernels.rk4 import integrate_explicit
from .kernels.simd import MAP_COLUMNS
from .kernels.types import Events, Outputs, Pulses, Tables, Windows
from .output import Chunk, ImpactEvents
from .parameters import ModelParameters
from .schedule import CageSchedule, SlipClock

#: phase-table grid points per ball spacing: GRID_PER_STEP per time step, within these bounds
#: (two per step, before issue 15, were not closer to Eq. 22 solved at every stage and took
#: twice as long to fill: docs/validation.md "The phase table's grid")
MIN_GRID, MAX_GRID = 4096, 1 << 20
GRID_PER_STEP = 1
#: rows of the step maps filled in one task after a change (a step waits for the tasks of
#: the rows it reads: small tasks let the first steps after a change start early)
MAP_TASK = 512
#: integration paths (Simulator(method=...)): the fast path first
METHODS = (LINEAR_MAP, EXPLICIT, DIRECT)
_UNFORCED = np.zeros((2, 4))
#: Tables' shift fields without a load that follows the shaft force
_NO_SHIFT = dict(shift=np.zeros((2, 4, 4)), n_shift=1, load_min=0.0, load_step=0.0)
_NO_TABLES = Tables(1.0, np.zeros((2, 4)), 1, np.zeros((2, MAP_COLUMNS)), 1, _UNFORCED,
                    _UNFORCED, **_NO_SHIFT)


class Simulator:
    """The bearing model, advanced chunk by chunk.

    ``method`` chooses how the equations are integrated: ``'linear_map'`` (default, the
    fast path: each RK4 step applied as its tabulated linear map, built once per
    parameter set), ``'explicit'`` (classical RK4 on the same tabulated coefficients, its
    reference) or ``'direct'`` (Eq. 22 solved at every RK4 stage, the reference of both,
    about 30x slower). The formulation must support the method (formulations/).
    ``record='accel'`` leaves out displacements, velocities and damping.
    """

    def __init__(self, params: ModelParameters | None = None, *, method: str = LINEAR_MAP,
                 record: str = "all") -> None:
        if method not in METHODS:
            raise ParameterError("method", method, "one of " + ", ".join(map(repr, METHODS)))
        if record not in ("all", "accel"):
            raise ParameterError("record", record, "'all' or 'accel'")
        self._method = method
        self._full = record == "all"
        #: also return the shaft angle (Chunk.shaft_angle): 0 (False) no, 1 (True) at every
        #: step, M at every absolute step that is a multiple of M (the DAQ's rate where it
        #: reads it, daq/transmission.py)
        self.shaft_angle_output = 0
        #: return the cage angle at every step (Chunk.cage_angle; None when False: the
        #: sample stream does not read it)
        self.cage_angle_output = True
        self._tables: OrderedDict[tuple, Tables] = OrderedDict()
        self._params = params or ModelParameters()
        self._dt = self._params.dt
        self.reset()

    # -- state --------------------------------------------------------------
    def reset(self) -> None:
        """Back to t = 0, ball 1 on the load line, at quasi-static equilibrium."""
        self._step = 0
        self._evolution = Evolution(self._params, self._dt)
        self._clock: SlipClock | None = None
        self._set_model(self._evolution.in_force(0))
        kin = self._derived.kin
        self._schedule = CageSchedule(self._dt, 0, 0.0, kin.cage_speed, 0.0,
                                      2.0 * math.pi * kin.shaft_hz, slip=self._params.slip.std,
                                      clock=self._slip_clock(self._params))
        self._pending = Pulses.empty()
        self._pending_windows = Windows.empty()
        self._state = self._equilibrium(0.0)
        #: steps replaced since the start because the integration was not finite
        self.nonfinite_steps = 0

    def _slip_clock(self, params: ModelParameters) -> SlipClock | None:
        """The slip clock of ``params`` (the same one while its seed and knot length hold)."""
        sl = params.slip
        if sl.std <= 0.0:
            return self._clock
        steps = max(1, int(round(sl.correlation_time / self._dt)))
        if self._clock is None or (self._clock.seed, self._clock.knot_steps) != (sl.seed, steps):
            self._clock = SlipClock(sl.seed, steps)
        return self._clock

    @property
    def params(self) -> ModelParameters:
        """The parameters as set (a ramp's target, a growing defect's initial size)."""
        return self._params

    @property
    def current_params(self) -> ModelParameters:
        """The parameters in force at :attr:`time` (a ramp's or a growth's present value)."""
        return self._derived.params

    @property
    def derived(self) -> DerivedConstants:
        """The derived constants in force (physics/derived.py)."""
        return self._derived

    @property
    def method(self) -> str:
        return self._method

    @property
    def tables(self) -> Tables | None:
        """The phase and step-map tables of the parameters in force (fast paths only)."""
        if self._fill is not None:
            self._fill.wait_all()
        return self._table

    @property
    def schedule(self) -> CageSchedule:
        return self._schedule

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
        return self._schedule.angle(self._step)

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
        new = (updates if isinstance(updates, ModelParameters)
               else self._params.with_updates(updates))
        if new.dt != self._dt:
            raise ParameterError("dt", new.dt, f"{self._dt:g} s (fixed while running; reset "
                                 "with a new Simulator to change it)")
        if new.formulation != self._params.formulation:
            raise ParameterError("formulation", new.formulation,
                                 f"'{self._params.formulation}' (the load path is fixed while "
                                 "running: a new Simulator changes it)")
        evolution = self._evolution.retarget(new, self._step)
        self._set_model(evolution.in_force(self._step))
        self._params, self._evolution = new, evolution
        self._rebase(self._step)

    def _rebase(self, n: int) -> None:
        """The schedule from step n on: the speeds in force there and, during a speed ramp,
        the acceleration to the next stair (physics/evolution.py)."""
        kin = self._derived.kin
        w_c, w_s, a_c, a_s = self._evolution.speeds(n, kin)
        p = self._derived.params
        self._schedule = self._schedule.rebased(n, w_c, w_s, a_c, a_s, slip=p.slip.std,
                                                clock=self._slip_clock(p))

    def _set_model(self, params: ModelParameters, n: int | None = None) -> None:
        """The constants of ``params`` in force from step ``n`` (default: the next step)."""
        derived = derive(params)
        if self._method not in derived.formulation.supports:
            raise ParameterError("formulation", params.formulation,
                                 f"one that supports method '{self._method}'")
        self._derived = derived
        if self._method == DIRECT:
            self._table, self._fill = None, None
        else:
            # the cage phase at step n: the new tables are filled from there on
            n = self._step if n is None else n
            psi = 0.0 if n == 0 else float(self._schedule.angles_at(np.array([float(n)]))[0])
            self._table, self._fill = self._tables_for(derived, psi)

    def _tables_for(self, d: DerivedConstants, psi: float) -> tuple[Tables, BlockFill | None]:
        """The tables of ``d`` (cached: the last 8). The fast path's are filled in the
        background from the block of cage phase ``psi`` on (:meth:`_wait_tables`: a step
        waits for the rows it reads), the explicit path's at once."""
        k = d.bearing
        # at standstill the phase never moves: the smallest grid
        period = k.spacing / d.kin.cage_speed if d.kin.cage_speed > 0.0 else 0.0
        n_grid = int(min(MAX_GRID, max(MIN_GRID, math.ceil(period * GRID_PER_STEP / self._dt))))
        w_dt = d.kin.cage_speed * self._dt
        key = (k, n_grid, w_dt, d.dynamics, self._method)
        forced = d.dynamics.forced != 0
        if key in self._tables:
            self._tables.move_to_end(key)
            tab, fill = self._tables[key]
            if fill is not None:
                fill.start()  # its blocks not filled yet go before any other table's
            return tab, fill
        table = _rows((n_grid + 1, 4))
        fill = None
        turning = d.dynamics.share != 0.0
        shift = _shift_table(k, d.dynamics, n_grid)
        if self._method == LINEAR_MAP:
            n_map = int(min(MAX_GRID, max(MIN_GRID // 2, math.ceil(period / self._dt))))
            tab = Tables(k.spacing, table, n_grid, _rows((n_map + 1, MAP_COLUMNS)), n_map,
                         np.zeros((n_map + 1, 4)) if forced else _UNFORCED,
                         np.zeros((n_map + 1, 4)) if turning else _UNFORCED, **shift)
            fill = _fill_from(tab, k, d.dynamics, w_dt, self._dt, psi)
        else:  # the explicit loop reads the phase table (and the shift table) only
            fill_rows(build_table, n_grid + 1, TABLE_BLOCK, k, d.dynamics, n_grid, table)
            tab = _NO_TABLES._replace(table=table, n_grid=n_grid, spacing=k.spacing, **shift)
        self._tables[key] = (tab, fill)
        while len(self._tables) > 8:
            self._tables.popitem(last=False)
        return tab, fill

    def _wait_tables(self, n_a: int, n_b: int) -> None:
        """Until the map rows (and the phase rows they read) of steps [n_a, n_b] are filled:
        those of the cage phases the steps cover, from a row behind to two rows ahead; all of
        them when the steps cover most of a spacing, or the cage slips (its phase is not
        monotonic in the step then)."""
        fill, tab = self._fill, self._table
        psi_a, psi_b = self._schedule.angles_at(np.array([float(n_a), float(n_b)]))
        rows = tab.n_map / tab.spacing  # map rows per radian
        span = (psi_b - psi_a) * rows + 2
        if self._schedule.slipping or span + 2 * TABLE_BLOCK >= tab.n_map:
            fill.wait_all()
            return
        j_a = int(math.floor((psi_a % tab.spacing) * rows))
        # a row of margin behind
        fill.wait([("map", m) for m in _blocks(j_a - 1, j_a + int(math.ceil(span)),
                                                tab.n_map, MAP_TASK)])

    def _equilibrium(self, psi: float) -> np.ndarray:
        """[x_s, v_s, x_h, v_h, x_q] at rest at cage angle ``psi`` (the formulation's); with a
        load that follows the shaft force (dyn.share), at rest under the turned load of the
        current step (Eq. 22 under it): the start-up from F_r's rest rang at 390x the running
        rms under a strong rotor force."""
        d = self._derived
        n = d.bearing.n_balls
        dyn = d.dynamics
        force = 0.0
        if dyn.share != 0.0:
            force = shaft_force(self._schedule.phase(self._step, self._step), dyn,
                                float(self._step))
        c0, c1, _, _, x = coefficients_at(psi, d.bearing, dyn,
                                          d.bearing.radial_load + dyn.share * force, -1.0,
                                          np.empty(n), np.empty(n), np.empty(n))
        xs, xh = MODULES[d.formulation.name].equilibrium(dyn, c0, c1, force)
        return np.array([xs, 0.0, xh, 0.0, x])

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
        n0, dt = self._step, self._dt
        whole = self._outputs(n_steps)
        xs, vs, xh, vh, a_s, a_h, nlz, ce = whole[1:]
        angles = np.empty(n_steps) if self.cage_angle_output else None
        stride = int(self.shaft_angle_output)
        shaft = np.empty(_multiples(n0, n0 + n_steps, stride)) if stride > 0 else None
        found = []
        n, end = n0, n0 + n_steps
        while True:
            if self._evolution.due(n):
                self._stair(n)
            stop = min(end, self._evolution.next_after(n))
            if self._fill is not None and not self._fill.complete:
                # tables still being filled: a block of steps at a time, each once its rows
                # are there (the samples do not depend on the cut)
                stop = min(stop, n + MAP_TASK)
                self._wait_tables(n, stop)
            i, j = n - n0, stop - n0
            found.append(self._segment(n, stop, whole.between(i, j)))
            if angles is not None:
                block_angles(self._schedule.phase(n, stop), n, stop - n, angles[i:j],
                             np.arange(stop - n, dtype=np.float64))
            if shaft is not None:
                first = -(-n // stride) * stride
                k = _multiples(n0, n, stride)
                shaft_angles(self._schedule.phase(n, n), first, stride,
                             shaft[k:k + _multiples(n, stop, stride)])
            n = stop
            if n >= end:
                break
        if self._evolution.due(end):  # a stair at the chunk's end: in force at self.time
            self._stair(end)
        self._step = end
        nonfinite = self._guard(whole)
        full = dict(housing_disp=xh, shaft_disp=xs, housing_vel=vh, shaft_vel=vs,
                    squeeze_damping=ce) if self._full else {}
        return Chunk(n0 * dt, dt, n0, housing_accel=a_h, shaft_accel=a_s, n_lz=nlz,
                     cage_angle=angles, shaft_angle=shaft, shaft_angle_stride=max(stride, 1),
                     impacts=ImpactEvents.concatenate(found),
                     nonfinite=nonfinite, **full)

    def _outputs(self, n_steps: int) -> Outputs:
        """Output arrays for ``n_steps`` steps (displacements, velocities and C_e only when
        every output is recorded)."""
        k = n_steps if self._full else 0
        xs, vs, xh, vh, ce = (np.empty(k) for _ in range(5))
        return Outputs(self._full, xs, vs, xh, vh, np.empty(n_steps), np.empty(n_steps),
                       np.empty(n_steps, dtype=np.int8), ce)

    def _stair(self, n: int) -> None:
        """At a step boundary of a ramp or of defect growth: the constants in force from
        step n on (the mechanical state and the phases continue)."""
        self._set_model(self._evolution.in_force(n), n)
        self._rebase(n)

    def _segment(self, n_a: int, n_b: int, out: Outputs) -> ImpactEvents:
        """Steps [n_a, n_b) with the constants in force; the impacts that start in them."""
        d, dt = self._derived, self._dt
        events, new, windows = self._new_events(n_a, n_b)
        if windows.t0.shape[0]:  # their coefficients over their span, once, at creation
            last = int(math.ceil(float(windows.t1.max()) / dt)) + 2
            fill_window_tables(windows, 0, self._schedule.phase(n_a, max(last, n_b + 1)),
                               d.bearing, d.dynamics)
        pulses = Pulses.concatenate([self._pending, new])
        windows = Windows.concatenate([self._pending_windows, windows])
        ev = Events(pulses, windows, _busy(pulses, windows))
        if n_b > n_a:
            self._integrate(n_a, n_b - n_a, ev, out)
            for fault in d.faults:  # what a fault adds to the housing's acceleration
                fault.add_housing_noise(self._schedule, n_a, n_b - n_a, out.a_h)
        t_end = n_b * dt
        keep = pulses.t0 + pulses.duration > t_end
        self._pending = Pulses(*(a[keep] for a in pulses))
        self._pending_windows = windows.select(windows.t1 > t_end)
        return events

    def _integrate(self, n_a: int, n_steps: int, ev: Events, out: Outputs) -> None:
        """The step kernel of the method over steps [n_a, n_a + n_steps)."""
        d = self._derived
        ph = self._schedule.phase(n_a, n_a + n_steps + 1)
        if self._method == LINEAR_MAP:
            integrate_map(self._state, n_a, n_steps, ph, d.dynamics, self._table, d.bearing,
                          ev, out)
        else:
            integrate_explicit(self._state, n_a, n_steps, ph, d.dynamics, d.bearing,
                               self._table or _NO_TABLES, ev, out, self._method == DIRECT)

    def warm(self, step: bool = True) -> None:
        """Load the step kernel now: numba reads it from its cache (or compiles it) at its
        first call, 10-40 ms, which a stream on a clock would otherwise spend in its first
        chunk; and the faults' (their events, the moving defects' windows). Calls with the
        arguments of real ones for no step and no window: nothing changes. ``step=False``:
        all but the step kernel (``bearing-sim warmup`` compiles that in another process)."""
        n, d = self._step, self._derived
        if step:
            ev = Events(self._pending, self._pending_windows,
                        _busy(self._pending, self._pending_windows))
            self._integrate(n, 0, ev, self._outputs(0))
        block_angles(self._schedule.phase(n, n), n, 0, np.empty(0), np.empty(0))
        self._guard(self._outputs(0))
        if self.shaft_angle_output:
            shaft_angles(self._schedule.phase(n, n), n, 1, np.empty(0))
        if d.faults:
            warm_impacts()
            self._schedule.warm()  # the faults' crossings with slip or a ramp
        for fault in d.faults:
            fault.warm()
        if any(f.holds_balls for f in d.faults):
            fill_window_tables(Windows.empty(), 0, self._schedule.phase(n, n + 1), d.bearing,
                               d.dynamics)

    def _guard(self, out: Outputs) -> int:
        """No non-finite sample leaves the simulator: should the integration ever diverge,
        the bad steps read 0 (rest), the state restarts at equilibrium at the current cage
        angle and the count is returned (reported by the node on /diagnostics)."""
        # one pass: a finite sum of squares (compiled, kernels/finite.py) means every sample
        # is finite (and below 1e154 m/s^2); anything else takes the exact test
        if math.isfinite(sum_of_squares(out.a_s, out.a_h)) and (
                np.isfinite(self._state[:4]).all()):
            return 0
        ok = np.isfinite(out.a_s) & np.isfinite(out.a_h)
        if ok.all() and np.isfinite(self._state[:4]).all():
            return 0
        bad = ~ok
        for a in (out.a_s, out.a_h, *((out.xs, out.vs, out.xh, out.vh, out.ce) if out.full
                                      else ())):
            a[bad | ~np.isfinite(a)] = 0.0
        self._state = self._equilibrium(self.cage_angle)
        self._pending = Pulses.empty()
        n = max(1, int(bad.sum()))
        self.nonfinite_steps += n
        return n

    def _new_events(self, n_a: int, n_b: int) -> tuple[ImpactEvents, Pulses, Windows]:
        """The faults' impacts and windows that start in steps [n_a, n_b), in time order."""
        parts = [f.events(self._schedule, n_a, n_b) for f in self._derived.faults]
        events, pulses = merge([(e, p) for e, p, _ in parts])
        return events, pulses, Windows.concatenate([w for _, _, w in parts])


def _multiples(n_a: int, n_b: int, m: int) -> int:
    """How many multiples of m lie in [n_a, n_b) (0 when m < 1)."""
    if m < 1 or n_b <= n_a:
        return 0
    return -(-n_b // m) - -(-n_a // m)


def _blocks(lo: int, hi: int, n: int, size: int) -> list[int]:
    """The blocks of ``size`` rows holding rows lo .. hi of a table whose rows 0 .. n cover
    one ball spacing (row n has phase 0 again): rows before 0 are the spacing's end, rows
    past n its start."""
    ranges = [(max(lo, 0), min(hi, n))]
    if lo < 0:
        ranges.append((n + lo, n))
    if hi > n:
        ranges.append((0, hi - n))
    return list(dict.fromkeys(b for a, z in ranges for b in range(a // size, z // size + 1)))


def _rows(shape: tuple[int, int]) -> np.ndarray:
    """A table's rows before they are filled: np.empty, so the caller does not touch (page
    in) the memory, the fill threads do; the test of the background fill makes it NaN, so
    that a row read before its block is there shows as a non-finite step."""
    return np.empty(shape)


#: the last shift tables built in this process (a dataset's runs of one fault share them)
_SHIFTS: "OrderedDict[tuple, dict]" = OrderedDict()


def _shift_table(k, dyn, n_grid: int) -> dict:
    """The shift table's fields of Tables (shift, n_shift, load_min, load_step) for a load
    that follows the shaft force (dyn.share), filled now (quasi_static.build_shift_table:
    SHIFT_LOADS loads over +- the share of the force's amplitude, a row per SHIFT_STRIDE
    phase-table rows; the last 8 kept: the kernels only read them); without, an empty
    table no kernel reads."""
    if dyn.share == 0.0:
        return _NO_SHIFT
    key = (k, dyn, n_grid)
    if key in _SHIFTS:
        _SHIFTS.move_to_end(key)
        return _SHIFTS[key]
    amp = dyn.share * (math.hypot(dyn.f1_re, dyn.f1_im) + math.hypot(dyn.f2_re, dyn.f2_im))
    n_shift = -(-n_grid // SHIFT_STRIDE)
    shift = np.zeros((n_shift + 1, SHIFT_LOADS + 2, 4))
    step = 2.0 * amp / (SHIFT_LOADS - 1)
    fill_rows(build_shift_table, n_shift + 1, TABLE_BLOCK, k, dyn, shift, n_shift, k.spacing,
              -amp, step)
    _SHIFTS[key] = dict(shift=shift, n_shift=n_shift, load_min=-amp, load_step=step)
    while len(_SHIFTS) > 8:
        _SHIFTS.popitem(last=False)
    return _SHIFTS[key]


def _fill_from(tab: Tables, k, dyn, w_dt: float, dt: float, psi: float) -> BlockFill:
    """Submit the blocks of the phase table and of the step maps, the maps' from the rows of
    cage phase ``psi`` on round the spacing, each right after the phase blocks it reads (a
    map row at phase p reads the phase table from p to p + omega_c dt). The maps go in
    tasks of MAP_TASK rows (their rows are independent), the phase table in TABLE_BLOCK rows
    (each block one warm-started Newton run, the same whatever the order)."""
    tb, n_grid, n_map = TABLE_BLOCK, tab.n_grid, tab.n_map
    n_phase = -(-(n_grid + 1) // tb)
    n_tasks = -(-(n_map + 1) // MAP_TASK)
    fill = BlockFill()
    submitted: set[int] = set()

    def phase_block(p: int) -> tuple:
        if p not in submitted:
            fill.submit(("phase", p), build_table, k, dyn, n_grid, tab.table, p * tb,
                        min((p + 1) * tb, n_grid + 1))
            submitted.add(p)
        return ("phase", p)

    # from the task of the row before the phase: the first rows the next steps read
    first = (int(math.floor((psi % tab.spacing) * n_map / tab.spacing)) - 1) // MAP_TASK
    reach = w_dt * n_grid / tab.spacing  # phase rows a step spans
    for i in range(n_tasks):
        m = (first + i) % n_tasks
        j0, j1 = m * MAP_TASK, min((m + 1) * MAP_TASK, n_map + 1)
        lo = int(math.floor(j0 * n_grid / n_map))
        hi = int(math.ceil((j1 - 1) * n_grid / n_map + reach)) + 1
        deps = [phase_block(p) for p in _blocks(lo, hi, n_grid, tb)]
        fill.submit(("map", m), _map_block, fill, deps, dyn, tab, w_dt, dt, j0, j1)
    for p in range(n_phase):  # the phase rows no map row reads (the explicit steps may)
        phase_block(p)
    fill.start()
    return fill


def _map_block(fill: BlockFill, deps: list, dyn, tab: Tables, w_dt: float, dt: float,
               j0: int, j1: int) -> None:
    fill.wait(deps)
    build_map(dyn, tab, w_dt, dt, j0, j1)


def _busy(pulses: Pulses, windows: Windows) -> Pulses:
    """The union of the pulses' and the windows' intervals, sorted and merged: the steps
    the fast path integrates explicitly."""
    if not windows.t0.shape[0]:
        return pulses
    t0 = np.concatenate([pulses.t0, windows.t0])
    t1 = np.concatenate([pulses.t0 + pulses.duration, windows.t1])
    order = np.argsort(t0, kind="stable")
    t0, t1 = t0[order], t1[order]
    reach = np.maximum.accumulate(t1)
    start = np.ones(t0.shape[0], dtype=bool)
    start[1:] = t0[1:] > reach[:-1]
    idx = np.flatnonzero(start)
    ends = np.maximum.reduceat(t1, idx)
    return Pulses(t0[idx], ends - t0[idx], np.zeros(idx.shape[0]))
