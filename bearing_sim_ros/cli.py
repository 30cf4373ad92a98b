"""The ``bearing-sim`` command: run the bearing model without ROS.

    bearing-sim simulate --params config/default.yaml --duration 1.0 --out run.npz
    bearing-sim simulate --set radial_load=500 --set defect.angle_deg=1.9 --duration 0.5 \\
        --out run.npz
    bearing-sim record --params config/default.yaml --duration 10 [--out bags/NAME]
    bearing-sim bag reindex bags/NAME   # after a crash: repair, rebuild metadata.yaml
    bearing-sim figures --out docs/figures   # the paper's simulated figures
    bearing-sim plot bags/NAME --out run.png  # waveform, spectrum, envelope spectrum
    bearing-sim analyze bags/NAME [--plot run.png]   # condition-monitoring indicators
    bearing-sim params            # every parameter with unit, range and source
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from .errors import BearingSimError
from .params_file import parse_assignment, read_parameter_files


def load_parameters(files: Sequence[str], assignments: Sequence[str]):
    """Parameter files, then ``--set`` overrides: (ModelParameters, DaqParameters, rest).

    The files are the node's, so DAQ and node settings are accepted alongside the
    model's; ``rest`` holds the node settings, which offline commands do not use.
    """
    from .daq.parameters import DaqParameters
    from .physics.parameters import ModelParameters
    from .ros.settings import node_parameter_names
    from .specs import from_flat, parameter_specs

    flat: dict[str, Any] = read_parameter_files(files)
    for text in assignments:
        name, value = parse_assignment(text)
        flat[name] = value
    daq_names = {e.name for e in parameter_specs(DaqParameters)}
    node_names = node_parameter_names() - daq_names
    model = {k: v for k, v in flat.items() if k not in daq_names | node_names}
    daq = {k: v for k, v in flat.items() if k in daq_names}
    rest = {k: v for k, v in flat.items() if k in node_names}
    return from_flat(model, ModelParameters), from_flat(daq, DaqParameters), rest


def _simulate(args: argparse.Namespace) -> int:
    from .physics.simulator import Chunk, Simulator

    params, _, _ = load_parameters(args.params, args.set)
    if not (args.duration > 0 and math.isfinite(args.duration)):
        raise BearingSimError(f"--duration must be a positive number of seconds, got "
                              f"{args.duration}")
    out = Path(args.out)
    if out.suffix != ".npz":
        out = out.with_suffix(out.suffix + ".npz")
    if out.exists() and not args.force:
        raise BearingSimError(f"{out} exists; choose another --out or pass --force")
    if not out.parent.exists():
        raise BearingSimError(f"directory {out.parent} does not exist")
    sim = Simulator(params)
    n_total = int(round(args.duration / params.dt))
    chunk_steps = max(1, int(round(0.05 / params.dt)))
    chunks, t0 = [], time.perf_counter()
    done = 0
    while done < n_total:
        n = min(chunk_steps, n_total - done)
        chunks.append(sim.step(n))
        done += n
    elapsed = time.perf_counter() - t0
    c = Chunk.concatenate(chunks)
    m = sim.model
    arrays = {
        "t": c.t, "housing_accel": c.housing_accel, "shaft_accel": c.shaft_accel,
        "housing_disp": c.housing_disp, "shaft_disp": c.shaft_disp,
        "housing_vel": c.housing_vel, "shaft_vel": c.shaft_vel,
        "n_lz": c.n_lz, "cage_angle": c.cage_angle, "squeeze_damping": c.squeeze_damping,
        "impact_t": c.impacts.t, "impact_ball": c.impacts.ball,
        "impact_force": c.impacts.force, "impact_x_cmax": c.impacts.x_cmax,
        "impact_velocity": c.impacts.velocity, "impact_duration": c.impacts.duration,
        "params": np.array(json.dumps(params.to_flat(), sort_keys=True)),
        "bpfo": np.array(m.kin.bpfo), "dt": np.array(params.dt),
    }
    try:
        with open(out, "wb") as fh:
            np.savez(fh, **arrays)
    except OSError as e:
        raise BearingSimError(f"cannot write {out}: {e.strerror}") from None
    print(f"simulated {args.duration:g} s ({n_total} steps of {params.dt:g} s) in "
          f"{elapsed:.2f} s: {args.duration / elapsed:.1f}x real time")
    print(f"  speed {params.speed_rpm:g} rpm, load {params.radial_load:g} N, BPFO "
          f"{m.kin.bpfo:.2f} Hz, defect {'at %g deg' % params.defect.angle_deg if params.defect.enabled else 'none'}")
    print(f"  housing acceleration: rms {np.std(c.housing_accel):.4g} m/s^2, peak "
          f"{np.max(np.abs(c.housing_accel)):.4g} m/s^2; impacts {len(c.impacts)}; "
          f"N_LZ {int(c.n_lz.min())}..{int(c.n_lz.max())}")
    print(f"  wrote {out}")
    return 0


def bag_options(args: argparse.Namespace, custom: dict[str, str]):
    from .recorder.bag import BagOptions
    return BagOptions(compression=args.compression, chunk_size=int(args.chunk_size * 1024),
                      split_size=int(args.split_size * 1024 * 1024),
                      split_duration=args.split_duration, custom_data=custom)


def _record(args: argparse.Namespace) -> int:
    from .recorder.bag import default_bag_path
    from .recorder.generate import generate, progress_bar

    model, daq, rest = load_parameters(args.params, args.set)
    if not (args.duration > 0 and math.isfinite(args.duration)):
        raise BearingSimError(f"--duration must be a positive number of seconds, got "
                              f"{args.duration}")
    scenario = str(rest.get("scenario", "default"))
    out = Path(args.out) if args.out else default_bag_path(scenario)
    options = bag_options(args, {"scenario": scenario})
    show = progress_bar() if (args.duration >= 2.0 and sys.stderr.isatty()) else None
    r = generate(out, model, daq, args.duration,
                 chunk_period=float(rest.get("chunk_period", 0.02)),
                 max_block_samples=int(rest.get("max_block_samples", 20000)),
                 frame_id=str(rest.get("frame_id", "bearing_housing")), scenario=scenario,
                 options=options, progress=show)
    print(f"recorded {r.simulated:g} s at {daq.daq_rate:g} Hz in {r.elapsed:.2f} s "
          f"({r.simulated / r.elapsed:.1f}x real time): {r.samples} samples in {r.blocks} "
          f"blocks, {r.impacts} impacts")
    print(f"  wrote {r.path} (open it with rosbags, Foxglove or `ros2 bag info`)")
    return 0


def _bag(args: argparse.Namespace) -> int:
    from .recorder.reindex import reindex

    meta = reindex(args.bag)["rosbag2_bagfile_information"]
    print(f"{args.bag}: {meta['message_count']} messages, "
          f"{meta['duration']['nanoseconds'] * 1e-9:.3f} s, files "
          f"{', '.join(meta['relative_file_paths'])}")
    for t in meta["topics_with_message_count"]:
        print(f"  {t['topic_metadata']['name']:32s} {t['topic_metadata']['type']:30s} "
              f"{t['message_count']}")
    print(f"  rebuilt {Path(args.bag) / 'metadata.yaml'}")
    return 0


def _run(args: argparse.Namespace) -> int:
    """Node + recorder for a few seconds, then a summary of the bag."""
    import signal
    import subprocess

    from .physics.model import derive
    from .procstat import cpu_seconds
    from .recorder.bag import default_bag_path
    from .recorder.summary import read_stream, spectral_peaks

    model, daq, rest = load_parameters(args.params, args.set)  # bad input stops us here
    scenario = str(rest.get("scenario", "default"))
    out = Path(args.out) if args.out else default_bag_path(scenario)
    if out.exists():
        raise BearingSimError(f"{out} exists; a bag is never overwritten: choose another --out")
    env = dict(os.environ)
    env.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    env.setdefault("ROS_DOMAIN_ID", str(100 + os.getpid() % 100))
    ros_args = [a for f in args.params for a in ("--params-file", f)]
    for text in args.set:
        name, value = parse_assignment(text)
        ros_args += ["-p", f"{name}:={value}"]
    py = [sys.executable, "-m"]
    print(f"starting bearing_sim_node and bearing_sim_recorder for {args.duration:g} s "
          f"(ROS_DOMAIN_ID {env['ROS_DOMAIN_ID']}, loopback only) ...", flush=True)
    node = subprocess.Popen(py + ["bearing_sim_ros.ros.node", "--ros-args", *ros_args], env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    rec = subprocess.Popen(py + ["bearing_sim_ros.ros.recorder_node", "--ros-args", "-p",
                                 f"out:={out}", "-p", f"scenario:={scenario}"], env=env,
                           stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    try:
        first = out / f"{out.name}_0.mcap"
        deadline = time.monotonic() + 120
        # the file exists as soon as the recorder starts: wait until samples flow into it
        while not (first.exists() and first.stat().st_size > 100_000):
            for proc, name in ((node, "bearing_sim_node"), (rec, "bearing_sim_recorder")):
                if proc.poll() is not None:
                    raise BearingSimError(f"{name} exited: {proc.stderr.read().strip()}")
            if time.monotonic() > deadline:
                raise BearingSimError("no data reached the recorder within 120 s")
            time.sleep(0.1)
        time.sleep(0.5)
        cpu0, t0 = cpu_seconds(node.pid), time.monotonic()
        time.sleep(args.duration)
        cpu_share = (cpu_seconds(node.pid) - cpu0) / (time.monotonic() - t0)
    finally:
        rec.send_signal(signal.SIGINT)
        rec_err = rec.communicate(timeout=60)[1]
        node.send_signal(signal.SIGTERM)
        node.communicate(timeout=30)
    if rec.returncode != 0:
        raise BearingSimError(f"the recorder failed: {rec_err.strip()}")
    s = read_stream(out)
    if not s.info or not len(s.widths):
        raise BearingSimError(f"{out} holds no complete stream (no stream_info or no samples): "
                              "the recorder stopped before it received them")
    m = derive(model)
    bpfo = m.kin.bpfo
    print(f"\nscenario {scenario}: {model.speed_rpm:g} rpm, {model.radial_load:g} N, defect "
          + (f"at {model.defect.angle_deg:g} deg, a_d {model.defect.length * 1e3:g} mm"
             if model.defect.enabled else "none")
          + f"; BPFO {bpfo:.2f} Hz; contact constants '{model.contact.calibration}'")
    print(f"DAQ {s.rate:g} Hz: recorded {s.span:.2f} s, {int(s.widths.sum()):,} samples in "
          f"{len(s.widths)} blocks, {s.gaps} gaps; {len(s.impact_stamps)} impacts"
          + (f" (F_imp {s.impact_force.mean():.0f} N)" if len(s.impact_force) else ""))
    print(f"node: {cpu_share * 100:.0f} % of one core, i.e. {1 / max(cpu_share, 1e-9):.1f}x "
          "faster than real time; housing acceleration rms "
          f"{np.std(s.housing):.3g} m/s^2, peak {np.max(np.abs(s.housing)):.3g} m/s^2")
    f_max = min(s.rate / 2, 10 * bpfo)
    peaks = spectral_peaks(s.housing, s.rate, f_max, count=5)
    print(f"strongest spectral peaks up to {f_max:.0f} Hz (10 x BPFO):")
    for f, amp in peaks:
        print(f"  {f:8.2f} Hz = {f / bpfo:5.2f} x BPFO   {amp:.4g} m/s^2")
    size = sum(p.stat().st_size for p in out.glob("*.mcap"))
    print(f"bag: {out} ({size / 1e6:.1f} MB, MCAP + metadata.yaml); open it with rosbags, "
          "Foxglove or ros2 bag; docs/interfaces.md decodes a block into numpy")
    return 0


def _figures(args: argparse.Namespace) -> int:
    from .figures import make_all

    paths, table = make_all(args.out)
    for p in paths:
        print(f"  wrote {p}")
    print("BPFO harmonic amplitudes at 640 Hz sampling (m/s^2), 1X..4X:")
    for label, amps in table.items():
        print(f"  {label:14s} " + "  ".join(f"{a:.4f}" for a in amps))
    return 0


def _plot(args: argparse.Namespace) -> int:
    from .figures import plot_recording

    print(f"wrote {plot_recording(args.recording, args.out)}")
    return 0


def _analyze(args: argparse.Namespace) -> int:
    from .monitor.offline import analyze_bag, format_report

    band = tuple(args.band) if args.band else None
    report, analyzer, _ = analyze_bag(args.bag, window=args.window, band=band)
    print(format_report(report, analyzer))
    if args.plot:
        from .figures import plot_recording
        print(f"wrote {plot_recording(args.bag, args.plot)}")
    return 0


def _warmup(args: argparse.Namespace) -> int:
    """Compile every numba kernel into the on-disk cache (make does this after installing)."""
    from .daq.parameters import DaqParameters
    from .daq.virtual_daq import VirtualDaq
    from .physics.parameters import ModelParameters
    from .physics.simulator import Simulator

    t0 = time.perf_counter()
    for method in ("table", "direct"):
        for record in ("all", "accel"):
            c = Simulator(ModelParameters(), method=method, record=record).advance(0.0015)
    VirtualDaq(DaqParameters(daq_rate=51200.0), 5e-7).process(
        c.housing_accel, c.shaft_accel, c.n_lz)
    print(f"numba kernels compiled and cached in {time.perf_counter() - t0:.1f} s")
    return 0


def _params(args: argparse.Namespace) -> int:
    from .physics.parameters import parameter_specs

    for e in parameter_specs():
        rng = e.spec.describe_range() if (e.spec.minimum is not None or e.spec.choices) else ""
        print(f"{e.name:40s} {e.default!s:>12} {e.spec.unit:8s} {rng}")
        print(f"{'':40s} {e.spec.description}" + (f" [{e.spec.source}]" if e.spec.source else ""))
    return 0


def add_bag_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--compression", choices=("zstd", "lz4", "none"), default="zstd",
                   help="MCAP chunk compression (default zstd)")
    p.add_argument("--chunk-size", type=float, default=4096, metavar="KIB",
                   help="MCAP chunk size in KiB (default 4096)")
    p.add_argument("--split-size", type=float, default=0, metavar="MIB",
                   help="start a new file after this many MiB (default: no split)")
    p.add_argument("--split-duration", type=float, default=0, metavar="S",
                   help="start a new file after this many seconds (default: no split)")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="bearing-sim", description=__doc__.split("\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)
    sim = sub.add_parser("simulate", help="run the model offline and write an .npz")
    sim.add_argument("--params", action="append", default=[], metavar="FILE",
                     help="ROS parameter YAML (bearing_sim: ros__parameters:); repeatable, "
                          "later files override earlier ones")
    sim.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                     help="override one parameter, e.g. --set radial_load=500")
    sim.add_argument("--duration", type=float, required=True, help="simulated seconds")
    sim.add_argument("--out", required=True, help="output .npz file")
    sim.add_argument("--force", action="store_true", help="overwrite --out if it exists")
    sim.set_defaults(func=_simulate)
    run = sub.add_parser("run", help="run the node and the recorder for a while, then "
                                     "summarize the bag (make run)")
    run.add_argument("--params", action="append", default=[], metavar="FILE")
    run.add_argument("--set", action="append", default=[], metavar="NAME=VALUE")
    run.add_argument("--duration", type=float, default=5.0, help="seconds to record")
    run.add_argument("--out", help="bag directory (default bags/<scenario>_<timestamp>)")
    run.set_defaults(func=_run)
    rec = sub.add_parser("record", help="write the node's topics into a bag, offline")
    rec.add_argument("--params", action="append", default=[], metavar="FILE",
                     help="ROS parameter YAML, as for simulate; repeatable")
    rec.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                     help="override one parameter, e.g. --set daq_rate=2000000")
    rec.add_argument("--duration", type=float, required=True, help="simulated seconds")
    rec.add_argument("--out", help="bag directory (default bags/<scenario>_<timestamp>); "
                                   "never overwritten")
    add_bag_options(rec)
    rec.set_defaults(func=_record)
    bag = sub.add_parser("bag", help="bag tools")
    bag_sub = bag.add_subparsers(dest="bag_command", required=True)
    rei = bag_sub.add_parser("reindex", help="repair truncated MCAP files and rebuild "
                                             "metadata.yaml (after a crash)")
    rei.add_argument("bag", help="bag directory")
    rei.set_defaults(func=_bag)
    fig = sub.add_parser("figures", help="regenerate the paper's simulated figures as PNG")
    fig.add_argument("--out", default="docs/figures", help="directory (default docs/figures)")
    fig.set_defaults(func=_figures)
    plo = sub.add_parser("plot", help="waveform, spectrum and envelope spectrum of a bag or "
                                      "a simulate .npz")
    plo.add_argument("recording", help="bag directory or .npz")
    plo.add_argument("--out", required=True, help="PNG file to write")
    plo.set_defaults(func=_plot)
    ana = sub.add_parser("analyze", help="condition-monitoring indicators of a bag (the "
                                         "bearing_monitor analysis, offline)")
    ana.add_argument("bag", help="bag directory")
    ana.add_argument("--window", type=float, default=1.0, help="analysis window, s (the last "
                                                              "WINDOW seconds of the bag)")
    ana.add_argument("--band", type=float, nargs=2, metavar=("LOW", "HIGH"),
                     help="envelope band in Hz (default: chosen by spectral kurtosis)")
    ana.add_argument("--plot", metavar="FILE.png", help="also draw the recording")
    ana.set_defaults(func=_analyze)
    war = sub.add_parser("warmup", help="compile the numba kernels into their cache")
    war.set_defaults(func=_warmup)
    par = sub.add_parser("params", help="list every model parameter")
    par.set_defaults(func=_params)
    return parser


def main(args: Sequence[str] | None = None) -> int:
    parser = build_parser()
    ns = parser.parse_args(args)
    try:
        return ns.func(ns)
    except BearingSimError as e:
        print(f"bearing-sim: error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
