"""A dataset spec: a base scenario, sweep axes, repeats with seeds; expanded into runs and
validated as a whole before any run starts.

    base: config/default.yaml          # parameter file(s), relative to the spec (optional)
    set: {daq_rate: 12000.0,           # fixed overrides (optional), or drawn per run:
          transmission.rotor_harmonics: {log_random: [0.05, 2.0]}}   # (or random: uniform)
    duration: 2.0                      # s per run
    format: parquet                    # or mcap (a bag per run)
    seed: 0                            # of the random draws and of each run's seeds
    repeats: 2                         # runs per sweep point, each with its own seeds
    sweep:                             # the cartesian product, in this order
      fault: [healthy, outer_race, inner_race, rolling_element]
      fault_size: [0.178e-3, 0.356e-3]       # m, the length of the point's fault
      radial_load: {range: [100.0, 500.0], count: 3}
      speed_rpm: {random: [1000.0, 2000.0], count: 2}

Any parameter name of ``bearing-sim params`` (and the DAQ and node settings) can be an axis;
``fault`` (a fault type of physics/faults or ``healthy``) and ``fault_size`` are labels that
set the fault groups. A healthy point ignores ``fault_size`` (duplicate points are kept
once). Each run's seeds (:data:`REPEAT_SEEDS`: the sensor's noise, the slip, the machine's
vibration, a ball's wander and rough rolling, the ball set's sizes: each repeat another bearing
of the same lot) come from the spec's seed, the point and the repeat (numpy SeedSequence),
so the same spec gives the same runs. A ``set`` value {random: [lo, hi]} or {log_random:
[lo, hi]} is drawn afresh for every run (uniform, or uniform in its logarithm) from the
spec's seed, the point, the repeat and the name: a nuisance a training set should vary
without multiplying its runs (an axis's ``random`` draws are values shared by every point).
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
import zlib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from ...config.files import read_parameter_files, without_rcl_names
from ...config.scenario import all_entries, scenario_from_flat
from ...errors import BearingSimError, ConfigFileError, UnknownParameterError

FORMATS = ("parquet", "mcap")
#: the fault axis: its values and the parameter group each enables
FAULT_GROUPS = {"outer_race": "defect", "inner_race": "inner_defect",
                "rolling_element": "ball_defect"}
FAULT_VALUES = ("healthy", *FAULT_GROUPS)
LABEL_AXES = ("fault", "fault_size")
#: the seeds every repeat draws afresh, in the order of SeedSequence's words
REPEAT_SEEDS = ("sensor.seed", "slip.seed", "transmission.seed", "ball_defect.seed",
                "bearing.ball_size_seed")
_KEYS = {"base", "set", "duration", "format", "seed", "repeats", "sweep", "description"}
#: at most this many runs in one spec (a typo in a count should not start a week of runs)
MAX_RUNS = 1_000_000


class SpecError(BearingSimError):
    """A dataset spec that cannot be run (exit 2, nothing started)."""


@dataclass(frozen=True)
class Run:
    """One run of a dataset: its id, every parameter, its labels."""

    run_id: str
    index: int
    flat: dict[str, Any]            # every parameter name set for this run
    labels: dict[str, Any]
    duration: float
    format: str

    @property
    def file_name(self) -> str:
        return self.run_id + (".parquet" if self.format == "parquet" else "")


@dataclass
class Spec:
    path: Path
    base_files: list[Path]
    fixed: dict[str, Any]
    duration: float
    format: str
    seed: int
    repeats: int
    axes: list[tuple[str, list[Any]]]
    text: str = ""
    runs: list[Run] = field(default_factory=list)

    @property
    def digest(self) -> str:
        """A hash of everything that makes the runs (the expanded runs themselves)."""
        h = hashlib.sha256()
        for r in self.runs:
            h.update(json.dumps([r.run_id, r.flat, r.labels, r.duration, r.format],
                                sort_keys=True, default=str).encode())
        return h.hexdigest()


def _fail(where: str, what: str) -> SpecError:
    return SpecError(f"dataset spec: {where}: {what}")


def _axis_values(name: str, raw: Any, seed: int) -> list[Any]:
    """A list, {range: [lo, hi], count: n} (evenly spaced, both ends) or {random: [lo, hi],
    count: n} (seeded uniform draws)."""
    if isinstance(raw, list):
        if not raw:
            raise _fail(f"sweep.{name}", "an empty list")
        return list(raw)
    if isinstance(raw, dict) and set(raw) in ({"range", "count"}, {"random", "count"}):
        kind = "range" if "range" in raw else "random"
        lims, count = raw[kind], raw["count"]
        if not (isinstance(lims, list) and len(lims) == 2
                and all(isinstance(v, (int, float)) and not isinstance(v, bool)
                        and math.isfinite(v) for v in lims)):
            raise _fail(f"sweep.{name}.{kind}", f"{lims!r} is not two finite numbers [lo, hi]")
        if not (isinstance(count, int) and not isinstance(count, bool) and count >= 1):
            raise _fail(f"sweep.{name}.count", f"{count!r} is not an integer >= 1")
        lo, hi = float(lims[0]), float(lims[1])
        if kind == "range":
            return [float(v) for v in np.linspace(lo, hi, count)]
        rng = np.random.Generator(np.random.PCG64([seed, zlib.crc32(name.encode())]))
        return [float(v) for v in rng.uniform(lo, hi, count)]
    raise _fail(f"sweep.{name}", f"{raw!r}: expected a list, {{range: [lo, hi], count: n}} "
                                 "or {random: [lo, hi], count: n}")


#: the forms of a ``set`` value drawn afresh for every run: uniform, or log-uniform
PER_RUN = ("random", "log_random")


def _per_run(name: str, raw: Any) -> tuple[str, float, float] | None:
    """(kind, lo, hi) of a ``set`` value {random: [lo, hi]} or {log_random: [lo, hi]} (a draw
    per run), None for a plain value; SpecError naming ``set.name`` for a malformed one."""
    if not (isinstance(raw, dict) and len(raw) == 1 and next(iter(raw)) in PER_RUN):
        if isinstance(raw, dict):
            raise _fail(f"set.{name}", f"{raw!r}: a value, {{random: [lo, hi]}} or "
                                       "{log_random: [lo, hi]} (a draw per run)")
        return None
    kind, lims = next(iter(raw.items()))
    if not (isinstance(lims, list) and len(lims) == 2
            and all(isinstance(v, (int, float)) and not isinstance(v, bool)
                    and math.isfinite(v) for v in lims) and lims[0] <= lims[1]
            and (kind == "random" or lims[0] > 0)):
        valid = "0 < lo <= hi" if kind == "log_random" else "lo <= hi"
        raise _fail(f"set.{name}.{kind}", f"{lims!r} is not two finite numbers [lo, hi], "
                                          f"{valid}")
    return kind, float(lims[0]), float(lims[1])


def _draw(spec_seed: int, point: int, rep: int, name: str, kind: str, lo: float,
          hi: float) -> float:
    """Run (point, rep)'s own draw of ``name``: a pure function of the spec's seed, the
    point, the repeat and the name."""
    rng = np.random.Generator(np.random.PCG64([spec_seed, point, rep,
                                               zlib.crc32(name.encode())]))
    u = float(rng.uniform(0.0, 1.0))
    if kind == "log_random":
        return float(math.exp(math.log(lo) + u * (math.log(hi) - math.log(lo))))
    return lo + u * (hi - lo)


def load_spec(path: str | Path) -> Spec:
    """Read, expand and validate a spec: every run's scenario is built (so every value is
    checked against its range) before anything runs. Raises SpecError naming the key."""
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as e:
        raise SpecError(f"dataset spec {path}: cannot be read: {e.strerror}") from None
    try:
        doc = yaml.safe_load(text)
    except yaml.YAMLError as e:
        raise SpecError(f"dataset spec {path}: not YAML: {e}") from None
    if not isinstance(doc, dict):
        raise SpecError(f"dataset spec {path}: expected a mapping with 'duration' and 'sweep'")
    unknown = sorted(set(doc) - _KEYS)
    if unknown:
        raise _fail(unknown[0], f"unknown key (valid: {', '.join(sorted(_KEYS))})")
    base = doc.get("base", [])
    base = [base] if isinstance(base, str) else base
    if not (isinstance(base, list) and all(isinstance(b, str) for b in base)):
        raise _fail("base", f"{base!r} is not a file name or a list of them")
    files = [(path.parent / b) if not Path(b).is_absolute() else Path(b) for b in base]
    try:
        base_flat = without_rcl_names(read_parameter_files(files))
    except (ConfigFileError, OSError) as e:
        raise _fail("base", str(e)) from None
    fixed = doc.get("set", {}) or {}
    if not isinstance(fixed, dict):
        raise _fail("set", f"{fixed!r} is not a mapping of parameter names to values")
    duration = doc.get("duration")
    if not (isinstance(duration, (int, float)) and not isinstance(duration, bool)
            and math.isfinite(duration) and duration > 0):
        raise _fail("duration", f"{duration!r}: valid is a number of seconds > 0")
    fmt = doc.get("format", "parquet")
    if fmt not in FORMATS:
        raise _fail("format", f"{fmt!r}: valid is one of {', '.join(FORMATS)}")
    seed = doc.get("seed", 0)
    if not (isinstance(seed, int) and not isinstance(seed, bool) and 0 <= seed < 2 ** 31):
        raise _fail("seed", f"{seed!r}: valid is an integer in [0, 2^31)")
    repeats = doc.get("repeats", 1)
    if not (isinstance(repeats, int) and not isinstance(repeats, bool) and repeats >= 1):
        raise _fail("repeats", f"{repeats!r}: valid is an integer >= 1")
    sweep = doc.get("sweep", {}) or {}
    if not isinstance(sweep, dict):
        raise _fail("sweep", f"{sweep!r} is not a mapping of axis names to values")
    names = {e.name for _, e in all_entries()}
    axes = []
    for name, raw in sweep.items():
        if name not in names and name not in LABEL_AXES:
            raise _fail(f"sweep.{name}", str(UnknownParameterError(name, sorted(names))))
        values = _axis_values(name, raw, seed)
        if name == "fault":
            bad = [v for v in values if v not in FAULT_VALUES]
            if bad:
                raise _fail("sweep.fault", f"{bad[0]!r}: valid is one of "
                                           f"{', '.join(FAULT_VALUES)}")
        axes.append((name, values))
    for name, raw in fixed.items():
        if name not in names:
            raise _fail(f"set.{name}", str(UnknownParameterError(name, sorted(names))))
        drawn = _per_run(name, raw)
        for end in drawn[1:] if drawn else ():  # both ends valid: every draw between them
            try:
                scenario_from_flat({name: end})
            except BearingSimError as e:
                raise _fail(f"set.{name}.{drawn[0]}", str(e)) from None
    spec = Spec(path, files, {**base_flat, **fixed}, float(duration), fmt, seed, repeats, axes,
                text)
    spec.runs = _expand(spec)
    return spec


def _point(spec: Spec, values: dict[str, Any]) -> tuple[dict[str, Any], dict[str, Any]]:
    """(flat parameters, labels) of one sweep point."""
    flat = dict(spec.fixed)
    fault = values.get("fault")
    for name, v in values.items():
        if name not in LABEL_AXES:
            flat[name] = v
    if fault is not None:
        for group in FAULT_GROUPS.values():
            flat[f"{group}.enabled"] = False
        if fault != "healthy":
            flat[f"{FAULT_GROUPS[fault]}.enabled"] = True
    active = [g for g in FAULT_GROUPS.values() if _enabled(flat, g)]
    if "fault_size" in values and fault != "healthy":
        for g in active:
            flat[f"{g}.length"] = values["fault_size"]
    return flat, {"fault": fault}


def _enabled(flat: dict[str, Any], group: str) -> bool:
    from ...physics.parameters import ModelParameters
    default = getattr(ModelParameters(), group).enabled
    return bool(flat.get(f"{group}.enabled", default))


def _expand(spec: Spec) -> list[Run]:
    runs: list[Run] = []
    seen: set[str] = set()
    names = [n for n, _ in spec.axes]
    combos = itertools.product(*[v for _, v in spec.axes]) if spec.axes else [()]
    # the set values drawn per run (an axis of the same name replaces its set value)
    per_run = {name: d for name, raw in spec.fixed.items()
               if name not in names and (d := _per_run(name, raw)) is not None}
    points = 0
    for combo in combos:
        values = dict(zip(names, combo))
        flat, _ = _point(spec, values)
        key = json.dumps(flat, sort_keys=True, default=str)
        if key in seen:  # e.g. a healthy point for every fault_size
            continue
        seen.add(key)
        for rep in range(spec.repeats):
            if len(runs) >= MAX_RUNS:
                raise _fail("sweep", f"more than {MAX_RUNS} runs")
            # (SeedSequence's words are a prefix-stable stream: the first two as before the
            # others were added, the same sensor and slip seeds for an old spec)
            s = np.random.SeedSequence([spec.seed, points, rep]).generate_state(
                len(REPEAT_SEEDS))
            run_flat = {**flat, **{name: int(v % 2 ** 31) for name, v in zip(REPEAT_SEEDS, s)}}
            for name, drawn in per_run.items():
                run_flat[name] = _draw(spec.seed, points, rep, name, *drawn)
            index = len(runs)
            run_id = f"run{index:06d}"
            try:
                sc = scenario_from_flat(run_flat)
            except BearingSimError as e:
                raise _fail(f"run {run_id} ({_describe(values)})", str(e)) from None
            labels = _labels(sc, values, rep)
            runs.append(Run(run_id, index, run_flat, labels, spec.duration, spec.format))
        points += 1
    return runs


def _describe(values: dict[str, Any]) -> str:
    return ", ".join(f"{k} = {v}" for k, v in values.items()) or "the base scenario"


def _labels(sc, values: dict[str, Any], rep: int) -> dict[str, Any]:
    """What a training pipeline labels a run with."""
    m = sc.model
    fault, size, where = "healthy", 0.0, float("nan")
    for name, group in FAULT_GROUPS.items():
        g = getattr(m, group)
        if g.enabled:
            if fault != "healthy":
                fault = fault + "+" + name
            else:
                fault, size = name, g.length
                where = float(g.ball if group == "ball_defect" else g.angle_deg)
    return {"fault_type": fault, "fault_size": size, "fault_location": where,
            "speed_rpm": m.speed_rpm, "radial_load": m.radial_load,
            "daq_rate": sc.daq.daq_rate, "sensor_seed": sc.daq.sensor.seed,
            "slip_seed": m.slip.seed, "repeat": rep}


__all__ = ["FAULT_GROUPS", "FAULT_VALUES", "FORMATS", "Run", "Spec", "SpecError", "load_spec"]
