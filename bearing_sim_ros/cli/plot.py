"""``bearing-sim plot``: waveform, spectrum and envelope spectrum of a bag or an .npz."""

from __future__ import annotations

import argparse

from .common import new_file
from .progress import add_quiet_option, fraction_bar


def add_parser(sub) -> None:
    p = sub.add_parser("plot", help="waveform, spectrum and envelope spectrum of a bag or "
                                    "a simulate .npz")
    p.add_argument("recording", help="bag directory or .npz")
    p.add_argument("--out", required=True, help="PNG file to write (never overwritten "
                                                 "without --force)")
    p.add_argument("--force", action="store_true", help="overwrite --out if it exists")
    add_quiet_option(p)
    p.set_defaults(func=main)


def main(args: argparse.Namespace) -> int:
    from ..plots.recording import plot_recording

    out = new_file(args.out, args.force)
    with fraction_bar("reading", args.quiet) as show:
        path = plot_recording(args.recording, out, progress=show)
    print(f"wrote {path}")
    return 0
