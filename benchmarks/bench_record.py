"""Offline generation against the physics alone, in one run (issue "Speed where users wait",
item 2; docs/benchmarks.md).

    .venv/bin/python benchmarks/bench_record.py [--seconds 5] [--rounds 3]
                                                [--rates 51200,2000000]
                                                [--params config/cwru_6205_outer_race.yaml]

For each DAQ rate and scenario (the default one, then each --params file at that rate),
alternating rounds of: the physics alone (Simulator.step in the node's
20 ms chunks; with every output, and accelerations only as the stream
runs it), ``bearing-sim record``'s generator with its pipeline
(the stream in its own thread) and without it. Prints the best of the rounds in x real
time and the ratio of record to physics, then where a sequential record spends its time
(cProfile, cumulative: physics, DAQ, block tables, CDR, bag writing with compression).
Run it on an otherwise idle machine: the pipeline needs the second core. Whether the machine
gave it is measured in the same rounds: the physics alone again while another process keeps
a core busy ("beside a busy core"); on a machine with two free cores it runs as fast as
alone, and where it does not the record's stages lose the same share.
"""

from __future__ import annotations

import argparse
import cProfile
import platform
import pstats
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from bearing_sim_ros.bag.options import BagOptions
from bearing_sim_ros.offline.record import generate
from bearing_sim_ros.physics.simulator import Simulator

sys.path.insert(0, str(Path(__file__).resolve().parent))
from scenarios import add_params_argument, measured, scenario  # noqa: E402

#: (label, file suffix, function) of the profile's rows
PARTS = (("physics (Simulator.step)", "physics/simulator.py", "step"),
         ("DAQ (VirtualDaq.process)", "daq/virtual_daq.py", "process"),
         ("block tables (SampleStream.deliver less the DAQ)", "stream/sample_stream.py",
          "deliver"),
         ("CDR (encode_table)", "offline/record.py", "encode_table"),
         ("bag write (BagWriter.write)", "bag/writer.py", "write"),
         ("  of it zstd", "~", "<method 'compress' of 'zstandard.backend_c.ZstdCompressor' "
          "objects>"),
         ("  of it CRC-32 (all of the record)", "~", "<built-in method zlib.crc32>"))


def physics(scenario, seconds: float, record: str = "all") -> float:
    """Simulator.step alone in the node's chunks: with every output (the figure the issue
    was measured against) or accelerations only (``record='accel'``, what the stream runs)."""
    sim = Simulator(scenario.model, record=record)
    steps = int(round(scenario.node.chunk_period / scenario.model.dt))
    t0 = time.perf_counter()
    for _ in range(int(round(seconds / scenario.node.chunk_period))):
        sim.step(steps)
    return seconds / (time.perf_counter() - t0)


def physics_beside_busy_core(scenario, seconds: float) -> float:
    """:func:`physics` while a second process spins (a pure-Python loop, no I/O): the
    machine's second core, as the record's pipeline needs it."""
    spin = subprocess.Popen([sys.executable, "-c",
                             "import time\nt = time.time()\nwhile time.time() - t < 600: pass"])
    try:
        time.sleep(0.2)  # the spinner running
        return physics(scenario, seconds)
    finally:
        spin.kill()
        spin.wait()


def record(scenario, seconds: float, pipeline: bool, compression: str = "zstd",
           level: int = BagOptions.compression_level) -> float:
    with tempfile.TemporaryDirectory() as d:
        r = generate(Path(d) / "bag", scenario, seconds, pipeline=pipeline,
                     options=BagOptions(compression=compression, compression_level=level))
    return seconds / r.elapsed


def profile(scenario, seconds: float, options: BagOptions) -> None:
    with tempfile.TemporaryDirectory() as d:
        pr = cProfile.Profile()
        t0 = time.perf_counter()
        pr.enable()
        generate(Path(d) / "bag", scenario, seconds, pipeline=False, options=options)
        pr.disable()
        total = time.perf_counter() - t0
    stats = pstats.Stats(pr).stats
    cum = {}
    for label, suffix, fn in PARTS:
        cum[label] = sum(v[3] for (f, _, name), v in stats.items()
                         if f.endswith(suffix) and name == fn)
    cum[PARTS[2][0]] -= cum[PARTS[1][0]]
    print(f"  profile of a sequential record of {seconds:g} s (cProfile, {total:.3f} s in all):")
    for label, _, _ in PARTS:
        print(f"    {label:46s} {cum[label]:7.3f} s  {100 * cum[label] / total:5.1f} %")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seconds", type=float, default=5.0)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--rates", default="51200,2000000")
    ap.add_argument("--compression", default="zstd", help="of the recorded bags (zstd, the "
                    "default of bearing-sim record; lz4; none)")
    ap.add_argument("--compression-level", type=int, default=BagOptions.compression_level)
    ap.add_argument("--no-profile", action="store_true", help="skip the cProfile breakdown")
    add_params_argument(ap)
    a = ap.parse_args()
    print(f"# bench_record  {time.strftime('%Y-%m-%d %H:%M')}  {platform.processor() or ''} "
          f"{platform.machine()}, {a.seconds:g} s per run, best of {a.rounds}, "
          f"compression {a.compression} (level {a.compression_level})")
    for rate, (label, files) in ((float(r), m) for r in a.rates.split(",")
                                 for m in measured(a)):
        sc = scenario(files, f"daq_rate={rate}")
        # compile and warm every path (the first physics with every output loads its
        # kernels: 0.4 s, which made the first round's physics slow)
        record(sc, 0.1, True, a.compression, a.compression_level)
        physics(sc, 0.1)
        physics(sc, 0.1, "accel")
        runs = {"physics": lambda: physics(sc, a.seconds),
                "physics, accelerations only": lambda: physics(sc, a.seconds, "accel"),
                "record": lambda: record(sc, a.seconds, True, a.compression,
                                         a.compression_level),
                "record, no pipeline": lambda: record(sc, a.seconds, False, a.compression,
                                                      a.compression_level),
                "physics beside a busy core": lambda: physics_beside_busy_core(sc, a.seconds)}
        rounds = {k: [] for k in runs}
        for _ in range(a.rounds):
            for k, run in runs.items():
                rounds[k].append(run())
        best = {k: max(v) for k, v in rounds.items()}
        print(f"{label}, {rate:g} Hz: " + ", ".join(f"{k} {v:.1f}x" for k, v in best.items())
              + f"; record / physics {best['record'] / best['physics']:.2f} (against the "
              f"accelerations only {best['record'] / best['physics, accelerations only']:.2f}),"
              f" without the pipeline {best['record, no pipeline'] / best['physics']:.2f};"
              f" the second core: physics beside a busy core / alone "
              f"{best['physics beside a busy core'] / best['physics']:.2f}", flush=True)
        print("  each round: " + "; ".join(
            f"{k} " + " ".join(f"{x:.1f}" for x in v) for k, v in rounds.items()))
        if not a.no_profile:
            profile(sc, a.seconds, BagOptions(compression=a.compression,
                                              compression_level=a.compression_level))


if __name__ == "__main__":
    main()
