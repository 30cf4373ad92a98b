"""The stream in one thread, as the node runs it, beside its physics alone (issue 27, items 1
and 6; docs/benchmarks.md).

    .venv/bin/python benchmarks/bench_stream.py [--seconds 4] [--rounds 3]
        [--rates 12000,51200,2000000] [--params config/cwru_6205_outer_race.yaml ...]

For each DAQ rate, the default scenario and each --params file, alternated in rounds within
this run (the best of each): ``SampleStream.step`` in the node's chunks (chunk_period of the
scenario: the simulator, the virtual DAQ and the stamped tables, what the node's timer runs),
and the simulator alone with the stream's outputs (accelerations, the shaft angle the DAQ
reads). Prints x real time, the stream / physics ratio, and each scenario's stream against
the default's (the goal: >= 0.7).

With ``--reference REV`` it measures instead this tree's stream beside git revision REV's (a
temporary worktree, the same interpreter), each run in a fresh process, alternated over the
rounds, the best of each: per rate and scenario, both trees' x real time and each one's
ratio to its own default.
"""

from __future__ import annotations

import argparse
import os
import platform
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from scenarios import ROOT, add_params_argument, measured, reference_tree, scenario  # noqa: E402

from bearing_sim_ros.stream.sample_stream import SampleStream  # noqa: E402


def _stream(sc) -> SampleStream:
    st = SampleStream(sc.model, sc.daq, max_block_samples=sc.node.max_block_samples)
    st.warm()
    return st


def stream_rtf(sc, seconds: float) -> float:
    st = _stream(sc)
    steps = int(round(sc.node.chunk_period / sc.model.dt))
    st.step(steps)
    st.sim.tables  # every row filled (the background fill would share the core)
    n = int(round(seconds / sc.node.chunk_period))
    t0 = time.perf_counter()
    for _ in range(n):
        st.step(steps)
    return n * sc.node.chunk_period / (time.perf_counter() - t0)


def physics_rtf(sc, seconds: float) -> float:
    """The stream's simulator alone, with the outputs the stream asks of it."""
    sim = _stream(sc).sim
    steps = int(round(sc.node.chunk_period / sc.model.dt))
    sim.step(steps)
    sim.tables
    n = int(round(seconds / sc.node.chunk_period))
    t0 = time.perf_counter()
    for _ in range(n):
        sim.step(steps)
    return n * sc.node.chunk_period / (time.perf_counter() - t0)


#: a fresh process's stream in the tree it runs in (argv: tree, rate, seconds, files...)
_CHILD = """
import os, sys
sys.path.insert(0, os.path.join(sys.argv[1], "benchmarks"))
from bench_stream import stream_rtf
from scenarios import scenario
print(stream_rtf(scenario(sys.argv[4:], "daq_rate=" + sys.argv[2]), float(sys.argv[3])))
"""


def against_reference(ref: str, cases, rates: list[float], seconds: float,
                      rounds: int) -> None:
    """This tree's stream beside revision ``ref``'s, alternated in fresh processes."""
    def run(tree, rate, seconds, files) -> float:
        out = subprocess.run(
            [sys.executable, "-c", _CHILD, str(tree), f"{rate:g}", str(seconds),
             *(str(Path(f).resolve()) for f in files)],
            cwd=tree, env={**os.environ, "PYTHONPATH": str(tree)}, check=True,
            capture_output=True, text=True)
        return float(out.stdout.split()[-1])

    with reference_tree(ref) as wt:
        trees = {"this tree": ROOT, ref: wt}
        for tree in trees.values():  # fill both numba caches first (a fresh worktree's)
            for rate in rates:
                for _, files in cases:
                    run(tree, rate, 0.05, files)
        for rate in rates:
            best = {}
            for _ in range(rounds):
                for label, files in cases:
                    for name, tree in trees.items():
                        v = run(tree, rate, seconds, files)
                        best[label, name] = max(best.get((label, name), 0.0), v)
            for label, _ in cases:
                print(f"{rate:>9g} Hz  {label:24s} " + "  ".join(
                    f"{name} {best[label, name]:6.2f}x "
                    f"({best[label, name] / best[cases[0][0], name]:.2f} of its default's)"
                    for name in trees), flush=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seconds", type=float, default=4.0)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--rates", default="12000,51200,2000000")
    ap.add_argument("--reference", metavar="REV",
                    help="a git revision whose stream runs beside this tree's")
    add_params_argument(ap)
    a = ap.parse_args()
    print(f"# bench_stream  {time.strftime('%Y-%m-%d %H:%M')}  {platform.machine()}  "
          f"cores={os.cpu_count()}  {a.seconds:g} s per run, best of {a.rounds}")
    cases = measured(a)
    if a.reference:
        against_reference(a.reference, cases, [float(r) for r in a.rates.split(",")],
                          a.seconds, a.rounds)
        return
    for rate in (float(r) for r in a.rates.split(",")):
        scs = {label: scenario(files, f"daq_rate={rate}") for label, files in cases}
        best = {(label, kind): 0.0 for label, _ in cases for kind in ("stream", "physics")}
        for _ in range(a.rounds):
            for label, sc in scs.items():
                best[label, "stream"] = max(best[label, "stream"], stream_rtf(sc, a.seconds))
                best[label, "physics"] = max(best[label, "physics"],
                                             physics_rtf(sc, a.seconds))
        ref = best[cases[0][0], "stream"]
        for label, _ in cases:
            s, p = best[label, "stream"], best[label, "physics"]
            print(f"{rate:>9g} Hz  {label:24s} stream {s:6.2f}x  physics alone {p:6.2f}x  "
                  f"stream / physics {s / p:.2f}  stream / default's {s / ref:.2f}",
                  flush=True)


if __name__ == "__main__":
    main()
