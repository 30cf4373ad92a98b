"""``bearing-sim export``: a bag or a simulate .npz to Parquet, CSV, WAV or HDF5."""

from __future__ import annotations

import argparse

from .common import new_file
from .progress import add_quiet_option, fraction_bar


def add_parser(sub) -> None:
    from ..offline.export import FORMATS

    p = sub.add_parser("export", help="write a bag or a simulate .npz as Parquet, CSV, WAV "
                                      "(float32 at the DAQ rate) or HDF5")
    p.add_argument("source", help="bag directory or simulate .npz")
    p.add_argument("--format", required=True, choices=FORMATS)
    p.add_argument("--out", required=True, help="file to write (never overwritten without "
                                                "--force); sidecars beside it for the impacts "
                                                "and metadata where the format has no room")
    p.add_argument("--force", action="store_true", help="overwrite --out and its sidecars")
    add_quiet_option(p)
    p.set_defaults(func=main)


def main(args: argparse.Namespace) -> int:
    from ..offline.export import export, from_source, require_extra, sidecars

    out = new_file(args.out, args.force)
    for side in sidecars(out, args.format):
        new_file(side, args.force)
    require_extra(args.format)  # a missing extra is said before any work
    with fraction_bar("reading", args.quiet) as show:
        data = from_source(args.source, show)
    for path in export(data, args.format, out):
        print(f"wrote {path}")
    print(f"  {len(data.t):,} samples at {data.rate:g} Hz, channels "
          f"{', '.join(data.channels)}, {len(data.impacts['t'])} impacts")
    return 0
