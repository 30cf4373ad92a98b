"""What the commands share: the scenario options, the bag options, argument checks."""

from __future__ import annotations

import argparse
import math
import os
from pathlib import Path

from ..bag.options import COMPRESSIONS, LEVELS, BagOptions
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


def _finite(value: float, option: str, lo: float, what: str) -> float:
    if not (math.isfinite(value) and value >= lo):
        raise BearingSimError(f"{option} = {value} is invalid: valid is {what}")
    return value


def new_file(path: str | Path, force: bool = False, option: str = "--out") -> Path:
    """An output file that may be written: its directory exists and is writable, and it
    does not exist (unless ``force``). Checked before any work is done."""
    p = Path(path)
    if p.is_dir():
        raise BearingSimError(f"{option} {p} is a directory; give a file name")
    parent = p.parent if str(p.parent) else Path(".")
    if not parent.is_dir():
        raise BearingSimError(f"{option} {p}: directory {parent} does not exist")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise BearingSimError(f"{option} {p}: directory {parent} is not writable")
    if p.exists() and not force:
        raise BearingSimError(f"{p} exists; choose another {option} or pass --force")
    return p


def writable_dir(path: str | Path, option: str = "--out") -> Path:
    """An output directory: created if its parent exists; it must be writable."""
    p = Path(path)
    if p.exists() and not p.is_dir():
        raise BearingSimError(f"{option} {p} exists and is not a directory")
    if not p.exists():
        if not p.parent.is_dir():
            raise BearingSimError(f"{option} {p}: directory {p.parent} does not exist")
        try:
            p.mkdir()
        except OSError as e:
            raise BearingSimError(f"{option} {p}: cannot create it: {e.strerror}") from None
    if not os.access(p, os.W_OK | os.X_OK):
        raise BearingSimError(f"{option} {p} is not writable")
    return p


def add_bag_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--compression", choices=COMPRESSIONS, default=_BAG.compression,
                   help=f"MCAP chunk compression (default {_BAG.compression})")
    p.add_argument("--compression-level", type=int, default=_BAG.compression_level,
                   metavar="N", help=f"zstd level {LEVELS['zstd'][0]}..{LEVELS['zstd'][1]} "
                   f"or lz4 level {LEVELS['lz4'][0]}..{LEVELS['lz4'][1]} (default "
                   f"{_BAG.compression_level}, as rosbag2's MCAP writer; ignored with none)")
    p.add_argument("--chunk-size", type=float, default=_BAG.chunk_size / 1024, metavar="KIB",
                   help=f"MCAP chunk size in KiB (default {_BAG.chunk_size // 1024})")
    p.add_argument("--split-size", type=float, default=0, metavar="MIB",
                   help="start a new file after this many MiB (default: no split)")
    p.add_argument("--split-duration", type=float, default=0, metavar="S",
                   help="start a new file after this many seconds (default: no split)")


def bag_options(args: argparse.Namespace, custom: dict[str, str]) -> BagOptions:
    _finite(args.chunk_size, "--chunk-size", 1.0, "a number of KiB >= 1")
    _finite(args.split_size, "--split-size", 0.0, "a number of MiB >= 1, or 0 (no split)")
    _finite(args.split_duration, "--split-duration", 0.0,
            "a number of seconds > 0, or 0 (no split)")
    return BagOptions(compression=args.compression,
                      compression_level=args.compression_level,
                      chunk_size=int(args.chunk_size * 1024),
                      split_size=int(args.split_size * 1024 * 1024),
                      split_duration=args.split_duration, custom_data=custom)
