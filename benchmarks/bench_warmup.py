"""`bearing-sim warmup` from an empty cache: this tree, and a git revision beside it
(issue 27, item 5; docs/benchmarks.md).

    .venv/bin/python benchmarks/bench_warmup.py [--rounds 3] [--reference REV]

Each round runs ``bearing-sim warmup`` in a fresh process with an empty NUMBA_CACHE_DIR (the
state of a fresh clone), this tree and the reference alternated, and prints the seconds of
each run and the best and median of each tree. The reference runs from a temporary git
worktree with the same interpreter and packages (its own warmup, whatever it compiles).
"""

from __future__ import annotations

import argparse
import contextlib
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from scenarios import ROOT, reference_tree  # noqa: E402

_WARMUP = "import sys; from bearing_sim_ros.cli import main; sys.exit(main(['warmup']))"


def warmup_seconds(tree: Path) -> float:
    with tempfile.TemporaryDirectory() as cache:
        env = {**os.environ, "PYTHONPATH": str(tree), "NUMBA_CACHE_DIR": cache}
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-c", _WARMUP], cwd=tree, env=env, check=True,
                       capture_output=True)
        return time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--reference", metavar="REV", help="a git revision to run beside it")
    args = ap.parse_args()
    print(f"# bench_warmup  {time.strftime('%Y-%m-%d %H:%M')}  {platform.machine()}  "
          f"cores={os.cpu_count()}  python {platform.python_version()}")
    trees = {"this tree": ROOT}
    with contextlib.ExitStack() as stack:
        if args.reference:
            trees[args.reference] = stack.enter_context(reference_tree(args.reference))
        got: dict[str, list[float]] = {name: [] for name in trees}
        for r in range(args.rounds):
            for name, tree in trees.items():
                got[name].append(warmup_seconds(tree))
                print(f"round {r + 1}: {name:12s} {got[name][-1]:6.1f} s", flush=True)
    for name, t in got.items():
        print(f"{name:12s}: best {min(t):.1f} s, median {statistics.median(t):.1f} s "
              f"over {len(t)} runs from an empty cache")


if __name__ == "__main__":
    main()
