"""``bearing-sim analyze``: the bearing_monitor analysis over a recorded bag."""

from __future__ import annotations

import argparse


def add_parser(sub) -> None:
    p = sub.add_parser("analyze", help="condition-monitoring indicators of a bag (the "
                                       "bearing_monitor analysis, offline)")
    p.add_argument("bag", help="bag directory")
    p.add_argument("--window", type=float, default=1.0, help="analysis window, s (the last "
                                                            "WINDOW seconds of the bag)")
    p.add_argument("--band", type=float, nargs=2, metavar=("LOW", "HIGH"),
                   help="envelope band in Hz (default: chosen by spectral kurtosis)")
    p.add_argument("--plot", metavar="FILE.png", help="also draw the recording")
    p.set_defaults(func=main)


def main(args: argparse.Namespace) -> int:
    from ..offline.analyze import analyze_bag, format_report

    band = tuple(args.band) if args.band else None
    report, analyzer, _ = analyze_bag(args.bag, window=args.window, band=band)
    print(format_report(report, analyzer))
    if args.plot:
        from ..plots.recording import plot_recording
        print(f"wrote {plot_recording(args.bag, args.plot)}")
    return 0
