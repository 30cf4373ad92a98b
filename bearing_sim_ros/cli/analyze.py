"""``bearing-sim analyze``: the bearing_monitor analysis over a recorded bag."""

from __future__ import annotations

import argparse
import math

from ..errors import BearingSimError
from .common import new_file, positive_seconds
from .progress import add_quiet_option, fraction_bar


def add_parser(sub) -> None:
    p = sub.add_parser("analyze", help="condition-monitoring indicators of a bag (the "
                                       "bearing_monitor analysis, offline)")
    p.add_argument("bag", help="bag directory")
    p.add_argument("--window", type=float, default=1.0, help="analysis window, s (the last "
                                                            "WINDOW seconds of the bag)")
    p.add_argument("--band", type=float, nargs=2, metavar=("LOW", "HIGH"),
                   help="envelope band in Hz (default: chosen by spectral kurtosis)")
    p.add_argument("--plot", metavar="FILE.png", help="also draw the recording (never "
                                                      "overwritten)")
    add_quiet_option(p)
    p.set_defaults(func=main)


def main(args: argparse.Namespace) -> int:
    from ..offline.analyze import analyze_bag, format_report

    positive_seconds(args.window, "--window")
    plot = new_file(args.plot, option="--plot") if args.plot else None
    band = tuple(args.band) if args.band else None
    if band and not (0 < band[0] < band[1] and all(math.isfinite(b) for b in band)):
        raise BearingSimError(f"--band {band[0]:g} {band[1]:g} is invalid: valid is "
                              "0 < LOW < HIGH (Hz), at most half the sample rate")
    with fraction_bar("reading", args.quiet) as show:
        report, analyzer, _ = analyze_bag(args.bag, window=args.window, band=band,
                                          progress=show)
    print(format_report(report, analyzer))
    if plot:
        from ..plots.recording import plot_recording
        print(f"wrote {plot_recording(args.bag, plot)}")
    return 0
