"""Identify the CWRU rig's shared parameters from its four records (docs/validation.md,
"A real machine", the procedure): a coordinate search over the structure, noise, load, slip
and shaft parameters that are the same for every record, minimising the summed squared
deviations of the figures of bearing_sim_ros/offline/cwru.py in units of their tolerances,
plus ten times the squared excess of a figure over its tolerance (the targets are bands),
each capped (at 3 tolerances and an excess of 2, so that a figure the model cannot reach
does not drag the others), averaged over ``--seeds`` seed sets (the files' seeds, then
offline.cwru.seed_set 1, 2, ...). The faults themselves stay as the records' (0.007 in, the
data's README).

    .venv/bin/python benchmarks/cwru_identify.py [--budget 80] [--seconds 0] [--set N=V ...]
                                                 [--only NAME,...] [--seeds 1] [--workers 2]
                                                 [--all] [--write]

Starts from config/cwru_6205_*.yaml (and ``--set``), prints every accepted step and the
result as ``--set`` arguments; ``--write`` sets the result in the four files in place (their
shared values; comments, order and faults stay). Deterministic (every seed fixed). One
evaluation simulates the four records' lengths per seed set (10 s on one core of the 2-core
machine, 6 s on two). The committed set (docs/validation.md): 130 + 110 evaluations with
one seed set, then 90 with ``--seeds 4``, 2026-12-17.
"""

from __future__ import annotations

import argparse
import math
import time
from concurrent.futures import Executor
from pathlib import Path

from bearing_sim_ros.config.files import (
    parse_assignment,
    read_parameter_file,
    update_parameter_file,
)
from bearing_sim_ros.config.scenario import scenario_from_flat
from bearing_sim_ros.offline.cwru import (
    CASES,
    RECORDS,
    compare,
    process_pool,
    seed_set,
    shared_parameters,
)

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT.parent / "shared" / "data" / "cwru"
CONFIG = ROOT / "config"

#: (name, lower, upper, log scale?, first relative (log) or absolute step)
SEARCH = (
    ("radial_load", 5.0, 2000.0, True, 0.4),  # 50 N until 2026-12-21 (docs/validation.md)
    ("bearing.clearance", -30e-6, 20e-6, False, 5e-6),
    ("structure.cross_axis", 0.0, 1.0, False, 0.25),
    ("slip.std", 2e-4, 0.02, True, 0.7),
    ("transmission.direct", 0.0, 1.0, False, 0.05),
    ("transmission.mode1_hz", 2800.0, 4000.0, True, 0.03),
    ("transmission.mode1_damping", 0.005, 0.1, True, 0.3),
    ("transmission.mode1_participation", 0.01, 2.0, True, 0.4),
    ("transmission.mode2_hz", 1000.0, 3200.0, True, 0.08),
    ("transmission.mode2_participation", 0.0, 1.0, False, 0.03),
    ("transmission.mode2_damping", 0.005, 0.2, True, 0.3),
    ("transmission.mode3_hz", 800.0, 2000.0, True, 0.08),
    ("transmission.mode3_participation", 0.0, 1.0, False, 0.02),
    ("transmission.machine_noise", 1e-4, 0.05, True, 0.4),
    ("transmission.band_noise", 1e-3, 0.2, True, 0.3),
    ("transmission.noise_modulation", 0.0, 1.0, False, 0.15),
    ("forcing.unbalance", 1e-5, 1e-2, True, 0.5),
    ("forcing.bearing_share", 0.0, 1.0, False, 0.15),
    ("forcing.misalignment", 0.0, 2e-4, False, 1e-5),
    ("forcing.side_load", -500.0, 500.0, False, 20.0),
    ("bearing.ball_size_spread", 0.0, 5e-6, False, 0.5e-6),
)


#: the weight of a figure's excess over its tolerance (the targets are bands: a point with
#: every figure within beats one closer on most but outside on one)
BAND_WEIGHT = 10.0


def figure_loss(e: float) -> float:
    """A figure's part of the loss, ``e`` its deviation in units of its tolerance: e^2, plus
    BAND_WEIGHT times the squared excess over the tolerance; each capped (at 3 tolerances,
    and an excess of 2), so that a figure out of reach does not drag the others."""
    excess = min(max(abs(e) - 1.0, 0.0), 2.0)
    return min(e * e, 9.0) + BAND_WEIGHT * excess * excess


def loss(overrides: dict, seconds: float, config: Path, pool: Executor, seeds: int = 1,
         cases=CASES) -> tuple[float, int]:
    """The mean over ``seeds`` seed sets (the files' 0, then seed_set 1, 2, ...) of the summed
    figure losses over ``cases``, and how many figures are outside in all of them."""
    sets = [overrides] + [{**overrides, **seed_set(s)} for s in range(1, seeds)]
    total, fails = 0.0, 0
    for o in sets:
        for c in compare(DATA, config, o, seconds, pool, cases):
            for e in c.errors:
                total += figure_loss(e)
                fails += abs(e) > 1.0
    return total / len(sets), fails


def write(shared: dict, config: Path) -> None:
    """Each scenario file's shared values set in place (config.files.update_parameter_file:
    its comments and order kept, its fault untouched); a parameter the file does not name is
    added only if it differs from its default."""
    given = scenario_from_flat({}).to_flat()
    for case in CASES:
        path = config / case.config
        flat = read_parameter_file(path)
        update_parameter_file(path, {k: v for k, v in shared.items()
                                     if k in flat or v != given.get(k)})
        print(f"wrote {path}")


def search(x: dict, space, a, pool: Executor) -> tuple[dict, float, int, int]:
    """The coordinate search from ``x`` over ``space``: each parameter up and down by its
    step, the first step that lowers the loss taken; every step halved when none does."""
    steps = {name: step for name, _, _, _, step in space}
    cases = RECORDS if a.all else CASES
    best, fails = loss(x, a.seconds, a.config, pool, a.seeds, cases)
    used = 1
    print(f"# cwru_identify {time.strftime('%Y-%m-%d %H:%M')}  start: loss {best:.3f}, "
          f"{fails} figures outside", flush=True)
    while used < a.budget:
        improved = False
        for name, lo, hi, log, _ in space:
            for sign in (1.0, -1.0):
                if used >= a.budget:
                    break
                v = x[name]
                if log:
                    w = max(v, lo) * math.exp(sign * steps[name])
                else:
                    w = v + sign * steps[name]
                w = min(max(w, lo), hi)
                if w == v:
                    continue
                trial = {**x, name: w}
                f, n = loss(trial, a.seconds, a.config, pool, a.seeds, cases)
                used += 1
                if f < best:
                    best, fails, x, improved = f, n, trial, True
                    print(f"  {used:3d}: {name} = {w:.6g}: loss {f:.3f}, {n} outside",
                          flush=True)
                    break
        if not improved:
            for name in steps:
                steps[name] /= 2.0
            if all(steps[n] < 1e-3 * max(abs(x[n]), 1e-9) for n in steps):
                break
    return x, best, fails, used


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--budget", type=int, default=80, help="evaluations at most")
    ap.add_argument("--seconds", type=float, default=0.0,
                    help="simulated seconds per case (0: the real records' lengths)")
    ap.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                    help="start from (or fix) a shared parameter")
    ap.add_argument("--only", default="", help="comma-separated names to search (default all)")
    ap.add_argument("--all", action="store_true",
                    help="the loss over all fourteen records (offline.cwru.RECORDS: each "
                         "scenario file at its record's fault size and position), not the "
                         "calibration's four")
    ap.add_argument("--write", action="store_true",
                    help="write the result into config/cwru_6205_*.yaml")
    ap.add_argument("--seeds", type=int, default=1,
                    help="seed sets each evaluation averages over (0, then 1, 2, ...)")
    ap.add_argument("--workers", type=int, default=2,
                    help="processes evaluating the four cases (the same figures)")
    ap.add_argument("--config", type=Path, default=CONFIG,
                    help="directory of the cwru_6205_*.yaml to start from and write")
    a = ap.parse_args()
    start = shared_parameters(a.config)
    x = dict(parse_assignment(s) for s in a.set)
    only = set(filter(None, a.only.split(",")))
    unknown = sorted(only - {row[0] for row in SEARCH})
    if unknown:  # a name the search does not hold would be left out without a word
        ap.error(f"--only {','.join(unknown)}: not a searched parameter (the search holds "
                 f"{', '.join(row[0] for row in SEARCH)})")
    space = [row for row in SEARCH if not only or row[0] in only]
    defaults = {"transmission.mode2_hz": 2700.0, "transmission.mode2_participation": 0.0,
                "transmission.mode3_hz": 1320.0, "transmission.mode3_participation": 0.0,
                "bearing.clearance": 10e-6, "structure.cross_axis": 0.0,
                "bearing.ball_size_spread": 0.0, "forcing.unbalance": 1e-4,
                "transmission.band_noise": 0.01}
    given = scenario_from_flat({}).to_flat()  # a parameter's own default otherwise
    for name, *_ in space:
        x[name] = float(x.get(name, start.get(name, defaults.get(name, given[name]))))
    with process_pool(a.workers) as pool:
        x, best, fails, used = search(x, space, a, pool)
    print(f"# {used} evaluations: loss {best:.3f}, {fails} figures outside")
    print(" ".join(f"--set {n}={v:.6g}" if isinstance(v, float) else f"--set {n}={v}"
                   for n, v in x.items()))
    if a.write:
        write({**start, **{n: (float(f"{v:.4g}") if isinstance(v, float) else v)
                           for n, v in x.items()}}, a.config)


if __name__ == "__main__":
    main()
