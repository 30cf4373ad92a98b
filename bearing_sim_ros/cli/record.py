"""``bearing-sim record``: the node's topics into a bag, offline, on simulated time."""

from __future__ import annotations

import argparse
from pathlib import Path

from .common import (
    add_bag_options,
    add_scenario_options,
    bag_options,
    positive_seconds,
    scenario_of,
)
from .progress import add_quiet_option, fraction_bar


def add_parser(sub) -> None:
    p = sub.add_parser("record", help="write the node's topics into a bag, offline")
    add_scenario_options(p)
    p.add_argument("--duration", type=float, required=True, help="simulated seconds")
    p.add_argument("--out", help="bag directory (default bags/<scenario>_<timestamp>); "
                                 "never overwritten")
    add_bag_options(p)
    add_quiet_option(p)
    p.set_defaults(func=main)


def main(args: argparse.Namespace) -> int:
    from ..offline.paths import default_bag_path
    from ..offline.record import generate

    scenario = scenario_of(args)
    positive_seconds(args.duration)
    name = scenario.node.scenario
    out = Path(args.out) if args.out else default_bag_path(name)
    options = bag_options(args, {"scenario": name})
    with fraction_bar("recording", args.quiet) as show:
        r = generate(out, scenario, args.duration, options=options, progress=show)
    print(f"recorded {r.simulated:g} s at {scenario.daq.daq_rate:g} Hz in {r.elapsed:.2f} s "
          f"({r.simulated / r.elapsed:.1f}x real time): {r.samples} samples in {r.blocks} "
          f"blocks, {r.impacts} impacts")
    print(f"  wrote {r.path} (open it with rosbags, Foxglove or `ros2 bag info`)")
    return 0
