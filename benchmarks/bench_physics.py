"""Real-time factor of the physics core, and a plain scipy solve_ivp baseline.

    .venv/bin/python benchmarks/bench_physics.py [--seconds 5] [--baseline-ms 5]
    .venv/bin/python benchmarks/bench_physics.py --params config/cwru_6205_outer_race.yaml \
        [--kernels]                        # a scenario beside the default, one run
    .venv/bin/python benchmarks/bench_physics.py --in-a-row 4 [--params FILE]
    .venv/bin/python benchmarks/bench_physics.py --reference REV --reference-only \
        [--params config/cwru_6205_outer_race.yaml]   # this tree against REV, alternating

Prints, for the default defective case (Table 1/2, 1500 rpm, 100 N, dt = 5e-7 s):
- the table path in node-sized chunks (50 ms), recording accelerations only and all outputs;
- the same per formulation and per fault type and imperfection (inner race, rolling
  element, several at once, slip, unbalance), interleaved in the same run;
- the direct path (Eq. 22 solved at every RK4 stage);
- a straightforward scipy implementation of the same equations (solve_ivp, RK45, the
  quasi-static solve with scipy.optimize.brentq inside the right-hand side), over a short
  span, and the speed ratio against it. All figures come from this one run.

With ``--params FILE`` (repeatable), the simulator alone (50 ms chunks, accelerations only)
of the default scenario and of each file, interleaved three times (the best of each), and
with ``--kernels`` the map kernel of each, side by side with their ratios to the default,
and of each file without its slip, its load that turns and its shaft force (WITHOUT).
With ``--in-a-row N``, N simulators built one after the other in one process against a
fresh process for each (alternated): the speed of the k-th simulator of a process.
With ``--reference REV``, this tree's simulator against revision REV's, alternating in
child processes: the ``--case`` on the default scenario, or the ``--params`` scenario.
"""

from __future__ import annotations

import argparse
import math
import os
import platform
import sys
import time
from pathlib import Path

import numpy as np
from scipy import integrate, optimize

from bearing_sim_ros.physics.parameters import FORMULATIONS, ModelParameters
from bearing_sim_ros.physics.simulator import Simulator

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from scenarios import ROOT, add_params_argument, measured, reference_tree, scenario  # noqa: E402

#: the fault types and imperfections measured side by side (Table 1 bearing, 1500 rpm, 100 N)
FAULT_CASES = {
    "healthy": {"defect.enabled": False},
    "outer race": {},
    "inner race": {"defect.enabled": False, "inner_defect.enabled": True},
    "rolling element": {"defect.enabled": False, "ball_defect.enabled": True},
    "outer+inner+ball": {"inner_defect.enabled": True, "ball_defect.enabled": True},
    "outer, slip 2 %": {"slip.std": 0.02},
    "outer, unbalance": {"forcing.unbalance": 1e-4},
}


def real_time_factor(sim: Simulator, seconds: float, chunk: float) -> float:
    n_chunks = max(1, int(round(seconds / chunk)))
    sim.advance(chunk)  # warm-up (numba cache load, first allocation)
    t0 = time.perf_counter()
    for _ in range(n_chunks):
        sim.advance(chunk)
    return n_chunks * chunk / (time.perf_counter() - t0)


def kernel_ns_per_step(params: ModelParameters, steps: int = 1_000_000,
                       rounds: int = 5) -> dict[str, float]:
    """ns per step of the map loop, of the map loop as it was before the issue "Speed where
    users wait" (benchmarks/reference_kernel.py, on the same table) and of the explicit RK4
    loop on the same table: kernels only (no Python, no allocation), interleaved ``rounds``
    times; the best of each."""
    from reference_kernel import reference_map_run, row_major

    from bearing_sim_ros.physics.kernels.linear_map import integrate_map
    from bearing_sim_ros.physics.kernels.rk4 import integrate_explicit
    from bearing_sim_ros.physics.kernels.types import Events, Outputs, Pulses, Windows

    sim = Simulator(params, record="accel")
    d, tab = sim.derived, sim.tables
    ref_tab = tab._replace(maps=row_major(tab.maps))
    z = np.zeros(0)
    out = Outputs(False, z, z, z, z, np.empty(steps), np.empty(steps),
                  np.empty(steps, dtype=np.int8), z)
    ph = sim.schedule.phase(0, steps)
    pulses = Events(Pulses.empty(), Windows.empty(), Pulses.empty())
    # one pulse of no force over every step: the map loop's explicit steps (an impact's)
    held = Pulses(np.zeros(1), np.array([steps * params.dt]), np.zeros(1))
    held = Events(held, Windows.empty(), held)
    start = np.concatenate([sim.state, [0.0]])
    best = {"map": math.inf, "reference": math.inf, "explicit": math.inf,
            "impact steps": math.inf}
    for _ in range(rounds):
        for name in best:
            state = start.copy()
            t0 = time.perf_counter()
            if name == "map":
                integrate_map(state, 0, steps, ph, d.dynamics, tab, d.bearing, pulses, out)
            elif name == "impact steps":
                integrate_map(state, 0, steps, ph, d.dynamics, tab, d.bearing, held, out)
            elif name == "reference":
                reference_map_run(state, 0, steps, 0, ph, d.dynamics, ref_tab, out)
            else:
                integrate_explicit(state, 0, steps, ph, d.dynamics, d.bearing, tab, pulses, out,
                                   False)
            best[name] = min(best[name], (time.perf_counter() - t0) / steps * 1e9)
    return best


def print_kernels(params: ModelParameters) -> None:
    ns = kernel_ns_per_step(params)
    ns_map, ns_ref, ns_explicit = ns["map"], ns["reference"], ns["explicit"]
    print(f"kernels alone (best of 5, interleaved): map {ns_map:.1f} ns/step "
          f"({500 / ns_map:.1f}x), the map kernel before issue 15 {ns_ref:.1f} ns/step "
          f"(today's {ns_ref / ns_map:.2f}x faster), explicit RK4 on the same table "
          f"{ns_explicit:.1f} ns/step ({500 / ns_explicit:.1f}x)")


#: argv: chunks, updates (JSON), parameter files (JSON; none: the default scenario)
_CHILD = """
import json, sys, time
from bearing_sim_ros.config.scenario import load_scenario
from bearing_sim_ros.physics.simulator import Simulator
params = load_scenario(json.loads(sys.argv[3])).model.with_updates(json.loads(sys.argv[2]))
sim = Simulator(params, record="accel")
sim.advance(0.05)
n = int(sys.argv[1])
t0 = time.perf_counter()
for _ in range(n):
    sim.advance(0.05)
print(n * 0.05 / (time.perf_counter() - t0))
"""

#: argv: chunks, updates (JSON), simulators in a row, parameter files (JSON)
_ROW_CHILD = """
import json, sys, time
from bearing_sim_ros.config.scenario import load_scenario
from bearing_sim_ros.physics.simulator import Simulator
params = load_scenario(json.loads(sys.argv[4])).model.with_updates(json.loads(sys.argv[2]))
n = int(sys.argv[1])
def rtf(sim):
    t0 = time.perf_counter()
    for _ in range(n):
        sim.advance(0.05)
    return n * 0.05 / (time.perf_counter() - t0)
first = None
for _ in range(int(sys.argv[3])):
    sim = Simulator(params, record="accel")
    sim.advance(0.05)
    sim.tables  # every row filled (the background fill would share the core)
    first = sim if first is None else first
    print(rtf(sim), flush=True)
if int(sys.argv[3]) > 1:  # the first simulator again, after the row: the process's state
    print(rtf(first), flush=True)
"""


def in_a_row(count: int, seconds: float, files: list[str], rounds: int) -> None:
    """``count`` simulators one after the other in one process, against one simulator in a
    fresh process, alternated ``rounds`` times in this run: each one's x real time and its
    ratio to the fresh process's median, and to the first simulator of its own row (a fresh
    process's too, in the same process and round: the machine's drift cancels; issue 27,
    item 3)."""
    import json
    import subprocess

    n = str(max(1, int(round(seconds / 0.05))))

    def child(k: int) -> list[float]:
        r = subprocess.run([sys.executable, "-c", _ROW_CHILD, n, "{}", str(k),
                            json.dumps(files)],
                           check=True, capture_output=True, text=True)
        return [float(v) for v in r.stdout.split()]

    child(1)  # the numba cache warm
    fresh, row = [], []
    for _ in range(rounds):
        fresh += child(1)
        row.append(child(count))
    ref = float(np.median(fresh))
    label = files[0] if files else "default scenario"
    print(f"{label}: a fresh process {', '.join(f'{v:.2f}' for v in fresh)} x real time "
          f"(median {ref:.2f})")
    for i, r in enumerate(row):
        print(f"  {count} in a row, round {i + 1}: " + ", ".join(
            f"#{k + 1} {v:.2f}x ({v / ref:.2f})" for k, v in enumerate(r[:count]))
            + (f"; the first again {r[count]:.2f}x" if count > 1 else ""))
    med = [float(np.median([r[k] for r in row])) for k in range(count)]
    print("  median over the rounds, each position / a fresh process: " + ", ".join(
        f"#{k + 1} {v / ref:.2f}" for k, v in enumerate(med)))
    # the first of a row is a fresh process's simulator: against it, in the same process
    # and round, the machine's drift between processes and rounds cancels; and the first
    # timed again after the row (its last value): what the process's state, not the
    # simulator's freshness, does to a later one
    paired = [float(np.median([r[k] / r[0] for r in row])) for k in range(count)]
    print("  median over the rounds, each position / the first of its row: " + ", ".join(
        f"#{k + 1} {v:.2f}" for k, v in enumerate(paired)))
    if count > 1:
        again = float(np.median([r[count] / r[0] for r in row]))
        last = float(np.median([r[count - 1] / r[count] for r in row]))
        print(f"  the first simulator timed again after the row / its first timing: "
              f"{again:.2f}; the last of the row / the first again: {last:.2f}")


#: the imperfections a realistic scenario's map kernel is measured without (--kernels)
WITHOUT = {
    "without slip": {"slip.std": 0.0},
    "without the load that turns": {"forcing.load_following": False},
    "without the shaft force": {"forcing.unbalance": 0.0, "forcing.misalignment": 0.0},
}


def _applies(params: ModelParameters, upd: dict) -> bool:
    """Whether ``upd`` changes ``params`` (a scenario without slip has none to remove)."""
    flat = params.to_flat()
    return any(flat.get(k) != v for k, v in upd.items())


def side_by_side(a) -> None:
    """The simulator alone (and with --kernels its map kernel) of the default scenario and
    of each --params file, interleaved in this run (issue 27, items 2 and 6)."""
    cases = [(label, scenario(files).model) for label, files in measured(a)]
    rtf = {label: 0.0 for label, _ in cases}
    for _ in range(3):
        for label, params in cases:
            rtf[label] = max(rtf[label], real_time_factor(
                Simulator(params, record="accel"), a.seconds / 3, 0.05))
    ref = rtf[cases[0][0]]
    for label, _ in cases:
        print(f"simulator alone, 50 ms chunks, accelerations only, {label:28s}: "
              f"{rtf[label]:6.2f} x real time (default / it {ref / rtf[label]:.2f})")
    if a.kernels:
        kern = {label: kernel_ns_per_step(params) for label, params in cases}
        k0 = kern[cases[0][0]]["map"]
        for label, _ in cases:
            ns = kern[label]
            print(f"map kernel alone (best of 5), {label:28s}: {ns['map']:5.1f} ns/step "
                  f"(it / default {ns['map'] / k0:.2f}); its explicit steps (an impact's) "
                  f"{ns['impact steps']:.1f} ns/step; explicit RK4 on its table "
                  f"{ns['explicit']:.1f} ns/step")
        # where a realistic machine's map kernel spends its time: the same scenario without
        # each imperfection (slip, the load that turns, the shaft force), in this run
        for label, params in cases[1:]:
            for name, upd in WITHOUT.items():
                if not _applies(params, upd):
                    continue
                ns = kernel_ns_per_step(params.with_updates(upd))["map"]
                print(f"  {label}, {name:30s}: map kernel {ns:5.1f} ns/step "
                      f"(it / default {ns / k0:.2f})")


def against_reference(ref: str, seconds: float, rounds: int = 3,
                      case: str = "outer race", files: list[str] = ()) -> tuple[list, list]:
    """Real-time factors (default path, 50 ms chunks, accelerations only; the fault case
    ``case`` of FAULT_CASES on the default scenario, or the scenario of parameter ``files``
    as it is) of this tree and of git revision ``ref``, alternating in child processes
    within this one run."""
    import json
    import subprocess

    root = ROOT
    here, there = [], []
    with reference_tree(ref) as wt:
        n = str(max(1, int(round(seconds / 0.05))))
        upd = json.dumps({} if files else FAULT_CASES[case])
        paths = json.dumps([str(Path(f).resolve()) for f in files])
        for tree in (root, wt):  # compile both numba caches first
            subprocess.run([sys.executable, "-c", _CHILD, "1", upd, paths], cwd=tree,
                           check=True,
                           capture_output=True, env={**os.environ, "PYTHONPATH": str(tree)})
        for _ in range(rounds):
            for tree, got in ((wt, there), (root, here)):
                r = subprocess.run([sys.executable, "-c", _CHILD, n, upd, paths], cwd=tree,
                                   check=True,
                                   capture_output=True, text=True,
                                   env={**os.environ, "PYTHONPATH": str(tree)})
                got.append(float(r.stdout.strip()))
    return here, there


def scipy_baseline(params: ModelParameters, span: float) -> tuple[float, int]:
    """The same model written the obvious way: returns (real-time factor, RHS calls)."""
    sim = Simulator(params)  # only for its derived constants and the initial state
    m, st = sim.derived, sim.derived.dynamics
    k, o = m.bearing, m.bearing.outer
    w = m.kin.cage_speed
    imp = m.outer_race.impact
    alpha = m.outer_race.center
    calls = [0]

    def sink(rel: float) -> float:
        half = o.theta_d / 2
        if not (0 <= rel < o.theta_d) or o.sink_st[0] <= 0:
            return 0.0
        theta = half * math.sinh(o.sink_st[0] * rel / half) / math.sinh(o.sink_st[0]) \
            if rel < half else o.theta_d - rel
        sb = min(1.0, o.sink_ratio * math.sin(theta))
        return o.sink_radius * (1 - math.sqrt(1 - sb * sb))

    def quasi_static(psi: float):
        ang = psi + np.arange(k.n_balls) * k.spacing
        c = np.cos(ang)
        rel = (ang - o.entry[0]) % (2 * math.pi)
        inside = rel < o.theta_d
        off = k.offset + np.array([sink(r) for r in rel])
        kn = np.where(inside, o.kn, k.kn)

        def g(x):
            d = np.clip(x * c - off, 0, None)
            return np.sum(np.where(c > 0, kn * d ** 1.5 * c, 0.0)) - k.radial_load

        x = optimize.brentq(g, np.min(off[c > 0] / c[c > 0]), 1e-3, xtol=1e-16)
        d = np.clip(x * c - off, 0, None)
        loaded = (c > 0) & (d > 0)
        f = kn * d ** 1.5
        kb = np.sum(np.where(loaded, 1.5 * kn * np.sqrt(d) * c * c, 0.0))
        ce = np.sum(np.where(loaded, k.damping_coef * f ** k.damping_exp * c * c, 0.0))
        return x, kb, ce

    def impact_force(t: float) -> float:
        j = math.floor((w * t - alpha) / k.spacing)
        t0 = (alpha + j * k.spacing) / w
        if 0 <= t - t0 <= imp.duration:
            return (imp.force * m.outer_race.project(m.outer_race.edge_angles[0])
                    * math.sin(math.pi * (t - t0) / imp.duration))
        return 0.0

    def rhs(t, y):
        calls[0] += 1
        xs, vs, xh, vh = y
        xq, kb, ce = quasi_static(w * t)
        f = st.fr + kb * ((xs - xh) - xq)
        a_s = (-st.cs * vs - ce * (vs - vh) - st.ks * xs - f) * st.inv_ms
        a_h = (-st.ch * vh + ce * (vs - vh) + f - st.fr + impact_force(t)) * st.inv_mh
        return [vs, a_s, vh, a_h]

    t0 = time.perf_counter()
    integrate.solve_ivp(rhs, (0.0, span), sim.state, method="RK45", rtol=1e-8, atol=1e-15,
                        max_step=params.dt * 20)
    return span / (time.perf_counter() - t0), calls[0]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seconds", type=float, default=5.0, help="signal per table measurement")
    ap.add_argument("--baseline-ms", type=float, default=5.0, help="span of the scipy baseline")
    ap.add_argument("--rounds", type=int, default=5, help="alternations with --reference")
    ap.add_argument("--reference", metavar="GITREF",
                    help="also run the default path of this git revision, alternating with "
                         "this tree in the same run (e.g. 9432593, before the restructuring)")
    ap.add_argument("--case", default="outer race", choices=sorted(FAULT_CASES),
                    help="the fault case of the --reference comparison")
    ap.add_argument("--reference-only", action="store_true",
                    help="with --reference: only the comparison")
    ap.add_argument("--kernels", action="store_true",
                    help="only the kernels alone: today's map loop, the one before issue 15 "
                         "and the explicit RK4 loop, side by side")
    ap.add_argument("--in-a-row", type=int, default=0, metavar="N",
                    help="N simulators in a row in one process against a fresh process")
    add_params_argument(ap)
    a = ap.parse_args()
    params = ModelParameters()
    cpu = platform.processor() or platform.machine()
    print(f"# bench_physics  {time.strftime('%Y-%m-%d %H:%M')}  {cpu}"
          f"  cores={os.cpu_count()}  python {platform.python_version()}")
    if a.in_a_row:
        for _, files in measured(a):
            in_a_row(a.in_a_row, a.seconds / 3, files, a.rounds)
        return
    if a.reference and a.reference_only:
        print_reference(a)
        return
    if a.params:
        side_by_side(a)
        return
    if a.kernels:
        print_kernels(params)
        return
    t0 = time.perf_counter()
    Simulator(params)
    print(f"start-up (derive + table, numba cache warm): {time.perf_counter() - t0:.3f} s")
    # every formulation, interleaved three times: the best of each (the machine drifts)
    per_formulation = {f: 0.0 for f in FORMULATIONS}
    for _ in range(3):
        for f in FORMULATIONS:
            sim = Simulator(params.with_updates({"formulation": f}), record="accel")
            per_formulation[f] = max(per_formulation[f],
                                     real_time_factor(sim, a.seconds / 3, 0.05))
    # every fault type and imperfection (issue 13), interleaved three times: the best of each
    per_fault = {name: 0.0 for name in FAULT_CASES}
    for _ in range(3):
        for name, upd in FAULT_CASES.items():
            sim = Simulator(params.with_updates(upd), record="accel")
            per_fault[name] = max(per_fault[name], real_time_factor(sim, a.seconds / 3, 0.05))
    rtf_accel = per_formulation[params.formulation]
    rtf_all = real_time_factor(Simulator(params), a.seconds, 0.05)
    rtf_direct = real_time_factor(Simulator(params, method="direct"), 0.2, 0.05)
    rtf_ivp, calls = scipy_baseline(params, a.baseline_ms * 1e-3)
    print(f"linear-map path, 50 ms chunks, accelerations only : {rtf_accel:8.2f} x real time "
          f"({1e9 / (rtf_accel * 2e6):.1f} ns/step)")
    print(f"linear-map path, 50 ms chunks, all outputs        : {rtf_all:8.2f} x real time")
    print("linear-map path per formulation (accelerations only, best of 3): " + ", ".join(
        f"{f} {v:.2f}x" for f, v in per_formulation.items()))
    print("linear-map path per fault type (accelerations only, best of 3): " + ", ".join(
        f"{f} {v:.2f}x" for f, v in per_fault.items()))
    print(f"direct path (Eq. 22 at every RK4 stage)      : {rtf_direct:8.2f} x real time")
    print_kernels(params)
    print(f"scipy solve_ivp RK45 baseline ({a.baseline_ms:g} ms, {calls} RHS calls): "
          f"{rtf_ivp:.5f} x real time")
    print(f"ratio table/baseline: {rtf_accel / rtf_ivp:,.0f}x   direct/baseline: "
          f"{rtf_direct / rtf_ivp:,.0f}x")
    if a.reference:
        print_reference(a)


def print_reference(a) -> None:
    files = list(a.params or ())
    here, there = against_reference(a.reference, a.seconds, a.rounds, a.case, files)
    what = ", ".join(Path(f).stem for f in files) if files else a.case
    print(f"this tree vs {a.reference}, alternating, {what} (x real time): this "
          + ", ".join(f"{v:.2f}" for v in here) + f"; {a.reference} "
          + ", ".join(f"{v:.2f}" for v in there)
          + f"; best/best {max(here) / max(there):.3f}, "
          f"median/median {np.median(here) / np.median(there):.3f}")


if __name__ == "__main__":
    main()
