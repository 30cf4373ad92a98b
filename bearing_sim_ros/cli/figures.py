"""``bearing-sim figures``: regenerate the paper's simulated figures as PNG."""

from __future__ import annotations

import argparse

from .common import writable_dir
from .progress import add_quiet_option, fraction_bar


def add_parser(sub) -> None:
    p = sub.add_parser("figures", help="regenerate the paper's simulated figures as PNG")
    p.add_argument("--out", default="docs/figures", help="directory (default docs/figures)")
    add_quiet_option(p)
    p.set_defaults(func=main)


def main(args: argparse.Namespace) -> int:
    from ..plots.paper import make_all

    with fraction_bar("figures", args.quiet) as show:
        paths, table = make_all(writable_dir(args.out), progress=show)
    for p in paths:
        print(f"  wrote {p}")
    print("BPFO harmonic amplitudes at 640 Hz sampling (m/s^2), 1X..4X:")
    for label, amps in table.items():
        print(f"  {label:14s} " + "  ".join(f"{a:.4f}" for a in amps))
    return 0
