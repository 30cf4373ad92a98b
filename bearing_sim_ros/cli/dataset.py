"""``bearing-sim dataset SPEC.yaml --out DIR``: a parameter sweep on Dask (docs/dataset.md)."""

from __future__ import annotations

import argparse

from ..errors import BearingSimError
from .progress import add_quiet_option, fraction_bar


def add_parser(sub) -> None:
    p = sub.add_parser("dataset", help="a labelled dataset: a parameter sweep run on Dask "
                                       "(a LocalCluster here, or --scheduler)")
    p.add_argument("spec", help="dataset spec (YAML: base, set, duration, format, seed, "
                                "repeats, sweep; docs/dataset.md)")
    p.add_argument("--out", required=True, help="dataset directory (rerun to resume)")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--workers", type=int, help="workers of the embedded LocalCluster "
                                               "(default: one per core)")
    g.add_argument("--scheduler", metavar="ADDRESS", help="an existing Dask scheduler, e.g. "
                                                         "tcp://HOST:8786")
    p.add_argument("--check", action="store_true", help="validate the spec, print the runs "
                                                       "it makes, run nothing")
    add_quiet_option(p)
    p.set_defaults(func=main)


def main(args: argparse.Namespace) -> int:
    from ..offline.dataset import load_spec, run_sweep

    if args.workers is not None and args.workers < 1:
        raise BearingSimError(f"--workers {args.workers} is invalid: valid is an integer >= 1")
    spec = load_spec(args.spec)
    print(f"{len(spec.runs)} runs of {spec.duration:g} s ({spec.format}); axes: "
          + (", ".join(f"{n} ({len(v)})" for n, v in spec.axes) or "none")
          + f"; {spec.repeats} repeat(s)")
    if args.check:
        return 0
    with fraction_bar("runs", args.quiet) as show:
        result = run_sweep(spec, args.out, workers=args.workers, scheduler=args.scheduler,
                           progress=lambda done, total: show(done / max(total, 1)))
    print(f"{result.total} runs: {result.skipped} already done, {result.done} done now, "
          f"{result.failed} failed; manifest {result.manifest}")
    return 1 if result.failed else 0
