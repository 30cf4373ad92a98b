"""What the commands share: the scenario options, the bag options, argument checks."""

from __future__ import annotations

import argparse
import math

from ..bag.options import COMPRESSIONS, BagOptions
from ..config.scenario import Scenario, load_scenario
from ..errors import BearingSimError

_BAG = BagOptions()


def add_scenario_options(p: argparse.ArgumentParser) -> None:
    """--params FILE (repeatable) and --set NAME=VALUE (repeatable)."""
    p.add_argument("--params", action="append", default=[], metavar="FILE",
                   help="ROS parameter YAML (bearing_sim: ros__parameters:); repeatable, "
                        "later files override earlier ones")
    p.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                   help="override one parameter, e.g. --set radial_load=500")


def scenario_of(args: argparse.Namespace) -> Scenario:
    return load_scenario(args.params, args.set)


def positive_seconds(value: float, option: str = "--duration") -> float:
    if not (value > 0 and math.isfinite(value)):
        raise BearingSimError(f"{option} must be a positive number of seconds, got {value}")
    return value


def add_bag_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--compression", choices=COMPRESSIONS, default=_BAG.compression,
                   help=f"MCAP chunk compression (default {_BAG.compression})")
    p.add_argument("--chunk-size", type=float, default=_BAG.chunk_size / 1024, metavar="KIB",
                   help=f"MCAP chunk size in KiB (default {_BAG.chunk_size // 1024})")
    p.add_argument("--split-size", type=float, default=0, metavar="MIB",
                   help="start a new file after this many MiB (default: no split)")
    p.add_argument("--split-duration", type=float, default=0, metavar="S",
                   help="start a new file after this many seconds (default: no split)")


def bag_options(args: argparse.Namespace, custom: dict[str, str]) -> BagOptions:
    return BagOptions(compression=args.compression, chunk_size=int(args.chunk_size * 1024),
                      split_size=int(args.split_size * 1024 * 1024),
                      split_duration=args.split_duration, custom_data=custom)
