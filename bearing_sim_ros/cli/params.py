"""``bearing-sim params``: every model parameter with its default, unit, range and source."""

from __future__ import annotations

import argparse


def add_parser(sub) -> None:
    p = sub.add_parser("params", help="list every model parameter")
    p.set_defaults(func=main)


def main(args: argparse.Namespace) -> int:
    from ..physics.parameters import parameter_specs

    for e in parameter_specs():
        rng = e.spec.describe_range() if (e.spec.minimum is not None or e.spec.choices) else ""
        print(f"{e.name:40s} {e.default!s:>12} {e.spec.unit:8s} {rng}")
        print(f"{'':40s} {e.spec.description}" + (f" [{e.spec.source}]" if e.spec.source else ""))
    return 0
