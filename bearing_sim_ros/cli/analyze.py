"""``bearing-sim analyze``: the bearing_monitor analysis over a recorded bag."""

from __future__ import annotations

import argparse
import math

from ..errors import BearingSimError
from .common import add_scenario_options, new_file, positive_seconds, scenario_of
from .progress import add_quiet_option, fraction_bar


def add_parser(sub) -> None:
    p = sub.add_parser("analyze", help="condition-monitoring indicators and the fault type of "
                                       "a bag, or of a real recording (.mat, .npz, .wav, .csv)")
    p.add_argument("bag", help="bag directory, or a recording file: CWRU .mat or .npz (in g), "
                               ".wav, .csv (docs/monitor.md)")
    p.add_argument("--rate", type=float, help="sample rate of a recording, Hz (.mat and .npz do "
                                              "not say it; .wav does; .csv from a t column)")
    p.add_argument("--channel", help="which channel of a recording: DE (default), FE, BA for "
                                     "CWRU files, an index or a column name otherwise")
    p.add_argument("--units", choices=("m/s^2", "g"), help="units of a recording (default: g "
                                                          "for .mat/.npz, m/s^2 otherwise)")
    add_scenario_options(p)
    p.add_argument("--window", type=float, help="analysis window, s (the last "
                                                            "WINDOW seconds; default 1 s of a "
                                                            "bag, all of a recording)")
    p.add_argument("--band", type=float, nargs=2, metavar=("LOW", "HIGH"),
                   help="envelope band in Hz (default: chosen by spectral kurtosis)")
    p.add_argument("--monitor", metavar="FILE", action="append", default=[],
                   help="the monitor's parameters (a ROS parameter YAML, its bearing_monitor "
                        "section: the levels and the fault-type rules, e.g. "
                        "config/monitor/cwru_6205.yaml); repeatable, later files override")
    p.add_argument("--plot", metavar="FILE.png", help="also draw the recording (never "
                                                      "overwritten)")
    add_quiet_option(p)
    p.set_defaults(func=main)


def main(args: argparse.Namespace) -> int:
    from ..offline.analyze import analyze_bag, format_report

    if args.window is not None:
        positive_seconds(args.window, "--window")
    plot = new_file(args.plot, option="--plot") if args.plot else None
    band = tuple(args.band) if args.band else None
    if band and not (0 < band[0] < band[1] and all(math.isfinite(b) for b in band)):
        raise BearingSimError(f"--band {band[0]:g} {band[1]:g} is invalid: valid is "
                              "0 < LOW < HIGH (Hz), at most half the sample rate")
    from ..config.settings import monitor_settings_of
    from ..offline.recordings import is_recording
    settings = monitor_settings_of("--monitor", args.monitor)
    if is_recording(args.bag):
        return _recording(args, band, settings)
    if args.rate or args.channel or args.units or args.params or args.set:
        raise BearingSimError("--rate, --channel, --units, --params and --set are for a "
                              "recording file; a bag says all of it in its stream_info")
    with fraction_bar("reading", args.quiet) as show:
        report, analyzer, _ = analyze_bag(args.bag, window=args.window or 1.0, band=band,
                                          progress=show, settings=settings)
    print(format_report(report, analyzer))
    if plot:
        from ..plots.recording import plot_recording
        print(f"wrote {plot_recording(args.bag, plot)}")
    return 0


def _recording(args: argparse.Namespace, band, settings) -> int:
    """A real rig's recording: the bearing and the speed from --params/--set (or the file's
    RPM), the rate from --rate or the file."""
    from ..config.files import parse_assignment, read_parameter_files
    from ..offline.analyze import format_report
    from ..offline.recordings import analyze_recording, read_recording

    rec = read_recording(args.bag, rate=args.rate, channel=args.channel, units=args.units)
    given = {**read_parameter_files(args.params),
             **dict(parse_assignment(a) for a in args.set)}
    scenario = scenario_of(args)
    model = scenario.model
    if "speed_rpm" not in given:
        if rec.rpm is None:
            raise BearingSimError(f"{args.bag} does not say the shaft speed: give it with "
                                  "--set speed_rpm=RPM (and the bearing with --params FILE "
                                  "or --set bearing.*)")
        model = model.with_updates({"speed_rpm": rec.rpm})
    if band and band[1] > rec.rate / 2:
        raise BearingSimError(f"--band {band[0]:g} {band[1]:g} is invalid: valid is a band "
                              f"below the Nyquist frequency {rec.rate / 2:g} Hz")
    report, analyzer = analyze_recording(rec, model, window=args.window, band=band,
                                         settings=settings)
    b = model.bearing
    print(f"{rec.source.name}: channel {rec.channel}, {rec.accel.size:,} samples at "
          f"{rec.rate:g} Hz ({rec.accel.size / rec.rate:.2f} s); bearing Z = {b.n_balls}, "
          f"d = {b.ball_diameter * 1e3:g} mm, D_p = {b.pitch_diameter * 1e3:g} mm at "
          f"{model.speed_rpm:g} rpm")
    print(format_report(report, analyzer))
    return 0
