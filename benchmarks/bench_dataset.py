"""Dataset throughput on Dask: runs per minute with 1 and 2 workers, in one run, and the
per-run overhead against a bare ``record`` of the same scenario.

    .venv/bin/python benchmarks/bench_dataset.py [--runs 24] [--duration 1.0] [--rate 12000]
        [--params config/cwru_6205_outer_race.yaml]

A sweep of RUNS runs (outer race, inner race, ball and healthy at several loads, the CWRU
6205, sensor on, 1 % slip; with --params FILE, the same on that file, the third axis its
three fault sizes at its own load) into a fresh directory with one worker, then with two (the
LocalCluster's start-up included, and reported apart); the bare figure is the same runs
written in this process one after the other (dataset/run.execute without Dask) and the
same durations with ``bearing-sim record``'s generator (an MCAP bag), and the physics
alone (the runs' simulators, accelerations only). The workers load the
compiled kernels before the clock starts (reported with the cluster's start-up).
"""

from __future__ import annotations

import argparse
import os
import platform
import shutil
import statistics
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from scenarios import add_params_argument, measured  # noqa: E402

from bearing_sim_ros.physics.simulator import Simulator  # noqa: E402

SPEC = """{base}
set:
  bearing.n_balls: 9
  bearing.ball_diameter: 7.94e-3
  bearing.pitch_diameter: 39.04e-3
  speed_rpm: 1797.0
  daq_rate: {rate}
  sensor.enabled: true
  slip.std: 0.01
duration: {duration}
seed: 1
repeats: {repeats}
sweep:
  fault: [healthy, outer_race, inner_race, rolling_element]
  {third}
"""
#: the third axis: the default sweep's loads; a --params file's fault sizes (the CWRU rig's
#: 0.007, 0.014 and 0.021 in), at the file's own load
LOADS = "radial_load: [200.0, 400.0, 600.0]"
SIZES = "fault_size: [0.1778e-3, 0.3556e-3, 0.5334e-3]"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--runs", type=int, default=24, help="runs (a multiple of 12)")
    ap.add_argument("--duration", type=float, default=1.0, help="s per run")
    ap.add_argument("--rate", type=float, default=12000.0, help="DAQ rate, Hz")
    add_params_argument(ap)
    a = ap.parse_args()
    print(f"# bench_dataset  {time.strftime('%Y-%m-%d %H:%M')}  "
          f"{platform.processor() or platform.machine()}  cores={os.cpu_count()}  "
          f"python {platform.python_version()}")
    for label, files in measured(a):
        base = ("base: [" + ", ".join(str(Path(f).resolve()) for f in files) + "]"
                if files else "")
        text = SPEC.format(base=base, rate=a.rate, duration=a.duration,
                           repeats=max(1, a.runs // 12), third=SIZES if files else LOADS)
        print(f"== {label}")
        measure(text, a.duration, a.rate)


def measure(text: str, duration: float, rate: float) -> None:
    from distributed import Client, LocalCluster

    from bearing_sim_ros.config.scenario import scenario_from_flat
    from bearing_sim_ros.offline.dataset import load_spec, run_sweep
    from bearing_sim_ros.offline.dataset.run import execute
    from bearing_sim_ros.offline.record import generate

    tmp = Path(tempfile.mkdtemp(prefix="bench_dataset_"))
    try:
        spec_path = tmp / "spec.yaml"
        spec_path.write_text(text)
        spec = load_spec(spec_path)
        n = len(spec.runs)
        print(f"{n} runs of {duration:g} s at {rate:g} Hz")
        # bare: the same runs in this process (warm the kernels first)
        execute(spec.runs[0], str(_fresh(tmp / "warm", spec)))
        t0 = time.perf_counter()
        for run in spec.runs:
            sc = scenario_from_flat(run.flat)
            Simulator(sc.model, record="accel").advance(run.duration)
        physics_s = (time.perf_counter() - t0) / n
        t0 = time.perf_counter()
        bare = _fresh(tmp / "bare", spec)
        for run in spec.runs:
            execute(run, str(bare))
        bare_s = (time.perf_counter() - t0) / n
        t0 = time.perf_counter()
        for k, run in enumerate(spec.runs):
            generate(tmp / f"rec{k}", scenario_from_flat(run.flat), run.duration)
        record_s = (time.perf_counter() - t0) / n
        rates = {}
        for workers in (1, 2):
            t0 = time.perf_counter()
            cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                   host="127.0.0.1", dashboard_address=None, silence_logs=50)
            client = Client(cluster)
            client.run(_warm)  # every worker loads the compiled kernels (start-up, not runs)
            startup = time.perf_counter() - t0
            t1 = time.perf_counter()
            result = run_sweep(spec, tmp / f"w{workers}", client=client)
            sweep = time.perf_counter() - t1
            client.close()
            cluster.close()
            assert result.failed == 0 and result.done == n
            rates[workers] = n / sweep * 60.0
            print(f"{workers} worker(s): {rates[workers]:7.1f} runs/min ({sweep:.1f} s for {n} "
                  f"runs, {sweep / n * workers:.2f} s per run and worker); cluster start-up "
                  f"{startup:.1f} s")
        same = all((tmp / "w1" / "runs" / r.file_name).read_bytes()
                   == (tmp / "w2" / "runs" / r.file_name).read_bytes() for r in spec.runs)
        print(f"2 workers / 1 worker: {rates[2] / rates[1]:.2f}x (goal >= 1.7x); files "
              f"identical: {same}")
        per_run_1 = 60.0 / rates[1]
        print(f"per run: physics alone {physics_s:.3f} s, bare execute {bare_s:.3f} s, bare "
              f"record (MCAP) {record_s:.3f} s, in the 1-worker sweep {per_run_1:.3f} s: Dask "
              f"overhead {per_run_1 - bare_s:+.3f} s per run ({per_run_1 / bare_s:.2f}x)")
        sizes = [p.stat().st_size for p in (tmp / "w1" / "runs").glob("*.parquet")]
        print(f"file size: median {statistics.median(sizes) / 1e3:.0f} kB per run "
              f"({statistics.median(sizes) / (duration * rate):.2f} B per sample)")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def _warm() -> None:
    """Load the compiled kernels in a worker: a few ms of every fault type."""
    from bearing_sim_ros.physics.parameters import ModelParameters
    from bearing_sim_ros.physics.simulator import Simulator
    Simulator(ModelParameters().with_updates(
        {"inner_defect.enabled": True, "ball_defect.enabled": True, "slip.std": 0.01}),
        record="accel").advance(0.01)


def _fresh(root: Path, spec) -> Path:
    from bearing_sim_ros.offline.dataset.sweep import prepare
    prepare(spec, root)
    return root


if __name__ == "__main__":
    main()
