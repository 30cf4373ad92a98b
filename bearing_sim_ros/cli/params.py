"""``bearing-sim params``: every parameter of a scenario (the model's, the virtual DAQ's and
the node's) with its default, unit, range and source."""

from __future__ import annotations

import argparse

#: the heading of each group of config/scenario.GROUPS
HEADINGS = {"model": "the physics model", "daq": "the virtual DAQ (sensor, transmission path)",
            "node": "the node and the stream"}


def add_parser(sub) -> None:
    p = sub.add_parser("params", help="list every parameter (model, DAQ, node)")
    p.set_defaults(func=main)


def main(args: argparse.Namespace) -> int:
    from ..config.scenario import all_entries

    group = None
    for g, e in all_entries():
        if g != group:
            group = g
            print(f"# {HEADINGS[g]}")
        rng = e.spec.describe_range() if (e.spec.minimum is not None or e.spec.choices) else ""
        print(f"{e.name:40s} {e.default!s:>12} {e.spec.unit:8s} {rng}")
        print(f"{'':40s} {e.spec.description}" + (f" [{e.spec.source}]" if e.spec.source else ""))
    return 0
