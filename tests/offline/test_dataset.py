"""Datasets on Dask (issue 16): a spec validated before any run, a sweep on a LocalCluster
bound to 127.0.0.1, identical files with 1 and 2 workers, a worker and the client killed
mid-sweep and resumed with no run duplicated, missing or corrupt, a failed run recorded."""

import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

from bearing_sim_ros.cli import main
from bearing_sim_ros.offline.dataset import load_spec, open_dataset, run_sweep
from bearing_sim_ros.offline.dataset.run import FAIL_ENV, checksum

ROOT = Path(__file__).resolve().parents[2]

SPEC = """
set: {daq_rate: 12000.0, sensor.enabled: true, slip.std: 0.01}
duration: 0.2
seed: 5
repeats: 2
sweep:
  fault: [healthy, outer_race, inner_race, rolling_element]
  fault_size: [0.5e-3, 1.0e-3]
  radial_load: {range: [100.0, 300.0], count: 2}
"""


def _spec(tmp_path, text=SPEC, name="spec.yaml"):
    p = tmp_path / name
    p.write_text(text)
    return p


def _files(root):
    return {p.name: checksum(p) for p in sorted((root / "runs").glob("*.parquet"))}


def test_spec_expands_deterministically_with_labels(tmp_path):
    """4 fault types x 2 sizes x 2 loads, healthy kept once per load: 14 points, 2 repeats =
    28 runs; each repeat has its own seeds; the same spec expands to the same runs; random
    draws are seeded."""
    spec = load_spec(_spec(tmp_path))
    assert len(spec.runs) == 28
    healthy = [r for r in spec.runs if r.labels["fault_type"] == "healthy"]
    assert len(healthy) == 4 and all(r.labels["fault_size"] == 0.0 for r in healthy)
    sizes = {r.labels["fault_size"] for r in spec.runs if r.labels["fault_type"] == "inner_race"}
    assert sizes == {0.5e-3, 1.0e-3}
    a, b = spec.runs[0], spec.runs[1]
    assert a.labels["repeat"] == 0 and b.labels["repeat"] == 1
    for name in ("sensor.seed", "slip.seed", "transmission.seed", "ball_defect.seed"):
        assert a.flat[name] != b.flat[name], name
    # the sensor and slip seeds as before the other two were added (an old spec's runs)
    old = np.random.SeedSequence([5, 0, 1]).generate_state(2) % 2 ** 31
    assert (b.flat["sensor.seed"], b.flat["slip.seed"]) == tuple(int(v) for v in old)
    assert load_spec(_spec(tmp_path, name="again.yaml")).digest == spec.digest
    rnd = "duration: 0.1\nseed: 1\nsweep:\n  speed_rpm: {random: [1000.0, 2000.0], count: 3}\n"
    one = [r.flat["speed_rpm"] for r in load_spec(_spec(tmp_path, rnd, "r1.yaml")).runs]
    two = [r.flat["speed_rpm"] for r in load_spec(_spec(tmp_path, rnd, "r2.yaml")).runs]
    assert one == two and len(set(one)) == 3 and all(1000 <= v <= 2000 for v in one)


@pytest.mark.parametrize("text, culprit", [
    ("duration: 0\nsweep: {}\n", "duration"),
    ("duration: 1\nsweep: {radial_lod: [1, 2]}\n", "radial_lod"),
    ("duration: 1\nsweep: {radial_load: [100.0, -5.0]}\n", "radial_load"),
    ("duration: 1\nsweep: {fault: [outer, inner]}\n", "sweep.fault"),
    ("duration: 1\nsweep: {speed_rpm: {range: [1, 2], count: 0}}\n", "count"),
    ("duration: 1\nformat: hdf5\n", "format"),
    ("duration: 1\nbase: nothing.yaml\n", "base"),
    ("duration: 1\nrepeat: 2\n", "repeat"),
    ("duration: [1\n", "YAML"),
    ("duration: 1\nset: {radial_load: {random: [300.0, 100.0]}}\n", "set.radial_load.random"),
    ("duration: 1\nset: {radial_load: {log_random: [0.0, 100.0]}}\n", "set.radial_load"),
    ("duration: 1\nset: {radial_load: {uniform: [1.0, 2.0]}}\n", "set.radial_load"),
    ("duration: 1\nset: {radial_load: {random: [-50.0, 100.0]}}\n", "radial_load"),
])
def test_a_bad_spec_fails_before_any_run(tmp_path, capsys, text, culprit):
    """Exit 2, the culprit named, nothing written (the output directory is not created)."""
    out = tmp_path / "out"
    assert main(["dataset", str(_spec(tmp_path, text)), "--out", str(out)]) == 2
    assert culprit in capsys.readouterr().err
    assert not out.exists()


def test_a_set_value_drawn_per_run(tmp_path):
    """{log_random: [lo, hi]} in ``set``: every run (each point and repeat) its own value in
    [lo, hi], the same ones from the same spec, another spec seed other ones; a plain value
    and the runs' seeds as without it."""
    text = ("duration: 0.1\nseed: 3\nrepeats: 3\n"
            "set: {transmission.rotor_harmonics: {log_random: [0.05, 2.0]}, daq_rate: 12000.0}\n"
            "sweep:\n  radial_load: [100.0, 200.0]\n")
    runs = load_spec(_spec(tmp_path, text, "a.yaml")).runs
    values = [r.flat["transmission.rotor_harmonics"] for r in runs]
    assert len(values) == 6 and len(set(values)) == 6
    assert all(0.05 <= v <= 2.0 for v in values)
    again = load_spec(_spec(tmp_path, text, "b.yaml")).runs
    assert [r.flat["transmission.rotor_harmonics"] for r in again] == values
    other = load_spec(_spec(tmp_path, text.replace("seed: 3", "seed: 4"), "c.yaml")).runs
    assert set(r.flat["transmission.rotor_harmonics"] for r in other).isdisjoint(values)
    plain = load_spec(_spec(tmp_path, text.replace(
        "{log_random: [0.05, 2.0]}", "0.1"), "d.yaml")).runs
    assert all(r.flat["daq_rate"] == 12000.0 for r in runs)
    assert [r.flat["slip.seed"] for r in plain] == [r.flat["slip.seed"] for r in runs]


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """The sweep with one worker: the reference files."""
    tmp = tmp_path_factory.mktemp("ref")
    spec = load_spec(_spec(tmp))
    result = run_sweep(spec, tmp / "out", workers=1)
    assert (result.done, result.failed) == (28, 0)
    return tmp / "out", _files(tmp / "out")


def test_two_workers_give_the_same_files_as_one(tmp_path, reference):
    """The same spec on a 2-worker LocalCluster: every file and the manifest identical bit
    for bit; the dataset opens as an Arrow manifest and numpy runs."""
    ref_root, ref_files = reference
    spec = load_spec(_spec(tmp_path))
    result = run_sweep(spec, tmp_path / "out", workers=2)
    assert (result.done, result.failed, result.skipped) == (28, 0, 0)
    assert _files(tmp_path / "out") == ref_files and len(ref_files) == 28
    assert checksum(tmp_path / "out" / "manifest.parquet") == checksum(
        ref_root / "manifest.parquet")
    ds = open_dataset(tmp_path / "out")
    assert len(ds) == 28 and set(ds.manifest.column("status").to_pylist()) == {"ok"}
    run = ds.load("run000003")
    assert run.samples["housing_accel"].shape == (2400,)  # 0.2 s at 12 kHz
    assert run.labels["fault_type"] == ds.manifest.column("fault_type")[3].as_py()
    faulty = [r for r in ds.runs() if r.labels["fault_type"] != "healthy"]
    assert all(len(r.impacts["t"]) > 0 for r in faulty if r.labels["radial_load"] > 0)
    # a rerun of the same command does nothing but check
    again = run_sweep(spec, tmp_path / "out", workers=1)
    assert (again.skipped, again.done) == (28, 0)


def test_a_worker_killed_mid_sweep(tmp_path, reference):
    """SIGKILL one of two workers after the first run completes: Dask reschedules its task,
    the sweep completes; no run duplicated, missing or corrupt (the files equal the
    reference)."""
    from distributed import Client, LocalCluster

    _, ref_files = reference
    spec = load_spec(_spec(tmp_path))
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                           dashboard_address=None, silence_logs=50)
    client = Client(cluster)
    out = tmp_path / "out"
    box = {}
    try:
        pids = client.run(os.getpid)
        th = threading.Thread(target=lambda: box.setdefault(
            "r", run_sweep(spec, out, client=client)))
        th.start()
        end = time.monotonic() + 120
        while time.monotonic() < end and len(list((out / "runs").glob("*.json"))) < 2:
            time.sleep(0.05)
        os.kill(next(iter(pids.values())), signal.SIGKILL)
        th.join(timeout=300)
    finally:
        client.close()
        cluster.close()
    r = box["r"]
    assert (r.done + r.skipped, r.failed) == (28, 0)
    assert _files(out) == ref_files
    assert not list((out / "runs").glob(".*tmp*"))


def test_the_client_killed_mid_sweep_then_resumed(tmp_path, reference):
    """The whole `bearing-sim dataset` process group SIGKILLed mid-sweep (a machine that
    dies), rerun: the runs already written are skipped, the rest done; the files equal the
    reference, none duplicated or partial."""
    _, ref_files = reference
    spec = _spec(tmp_path)
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "bearing_sim_ros.cli", "dataset", str(spec), "--out", str(out),
           "--workers", "2", "--quiet"]
    proc = subprocess.Popen(cmd, cwd=ROOT, start_new_session=True, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE)
    end = time.monotonic() + 120
    while time.monotonic() < end and len(list((out / "runs").glob("*.json"))) < 4:
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait(timeout=30)
    time.sleep(1.0)
    first = len(list((out / "runs").glob("*.json")))
    assert 4 <= first < 28 and not (out / "manifest.parquet").exists()
    done = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    assert "already done" in done.stdout
    assert _files(out) == ref_files
    assert not list((out / "runs").glob(".*tmp*"))
    assert set(open_dataset(out).manifest.column("status").to_pylist()) == {"ok"}


def test_a_failed_run_is_recorded_and_redone(tmp_path, monkeypatch, capsys):
    """A run that fails is recorded with its reason, the sweep goes on (exit 1); the rerun
    redoes it."""
    text = "set: {daq_rate: 12000.0}\nduration: 0.1\nsweep: {radial_load: [100.0, 200.0, 300.0]}\n"
    spec = _spec(tmp_path, text)
    out = tmp_path / "out"
    monkeypatch.setenv(FAIL_ENV, "run000001")
    assert main(["dataset", str(spec), "--out", str(out), "--workers", "1"]) == 1
    m = open_dataset(out).manifest
    assert m.column("status").to_pylist() == ["ok", "failed", "ok"]
    assert "injected" in m.column("reason")[1].as_py()
    assert not (out / "runs" / "run000001.parquet").exists()
    monkeypatch.delenv(FAIL_ENV)
    assert main(["dataset", str(spec), "--out", str(out), "--workers", "1"]) == 0
    assert "2 already done, 1 done now" in capsys.readouterr().out
    other = _spec(tmp_path, text.replace("300.0", "400.0"), "other.yaml")
    assert main(["dataset", str(other), "--out", str(out)]) == 2  # another spec's directory


def test_memory_of_a_run_does_not_grow_with_its_duration(tmp_path):
    """A run is written in row groups while it is simulated: the peak of numpy/Python
    memory (tracemalloc) for 4 s of signal at 51.2 kHz is within 1.5x of that for 0.5 s
    (whole, 4 s would need 8 x 204,800 x 10 bytes more than 0.5 s)."""
    import tracemalloc

    from bearing_sim_ros.offline.dataset.run import execute
    from bearing_sim_ros.offline.dataset.sweep import prepare

    peaks = {}
    for duration in (0.5, 4.0):
        text = f"set: {{daq_rate: 51200.0}}\nduration: {duration}\n"
        spec = load_spec(_spec(tmp_path, text, f"m{duration}.yaml"))
        root = tmp_path / f"m{duration}"
        prepare(spec, root)
        execute(spec.runs[0], str(root))  # warm (tables, kernels)
        tracemalloc.start()
        record = execute(spec.runs[0], str(root))
        peaks[duration] = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
        assert record["status"] == "ok" and record["samples"] == int(duration * 51200)
    assert peaks[4.0] <= 1.5 * peaks[0.5], peaks


def test_an_existing_scheduler(tmp_path, capsys):
    """--scheduler ADDRESS uses a running cluster (here a LocalCluster on 127.0.0.1 started
    apart, as `dask scheduler` and `dask worker` would be); an unreachable one is an error."""
    from distributed import LocalCluster

    text = "set: {daq_rate: 12000.0}\nduration: 0.1\nsweep: {radial_load: [100.0, 200.0]}\n"
    spec = _spec(tmp_path, text)
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address=None, silence_logs=50) as cluster:
        assert main(["dataset", str(spec), "--out", str(tmp_path / "out"), "--scheduler",
                     cluster.scheduler_address, "--quiet"]) == 0
    assert "2 done now" in capsys.readouterr().out
    assert main(["dataset", str(spec), "--out", str(tmp_path / "out2"), "--scheduler",
                 "tcp://127.0.0.1:1", "--quiet"]) == 2
    assert "cannot reach the Dask scheduler" in capsys.readouterr().err


SMALL = """
set: {daq_rate: 12000.0, sensor.enabled: true}
format: FORMAT
duration: 0.3
seed: 9
sweep:
  fault: [healthy, outer_race, inner_race, rolling_element]
  radial_load: [100.0, 300.0]
"""


def _tree(root):
    """Every data file of the runs (a bag's files too) and its checksum, temporaries
    aside; the sidecars without their "seconds" (the run's own timing)."""
    import json

    runs = root / "runs"
    out = {}
    for p in sorted(runs.rglob("*")):
        rel = p.relative_to(runs)
        if not p.is_file() or any(part.startswith(".") for part in rel.parts):
            continue
        if p.suffix == ".json" and len(rel.parts) == 1:
            doc = json.loads(p.read_text())
            doc.pop("seconds")
            out[str(rel)] = doc
        else:
            out[str(rel)] = checksum(p)
    return out


#: the kill instants of each format: (runs complete, then seconds after the next run's
#: temporary appeared); the first run's file at once in both, then one later instant each
#: (three instants in each format took a minute per format, most of it processes starting)
KILLS = {"parquet": ((0, 0.0), (5, 0.08)), "mcap": ((0, 0.0), (2, 0.03))}


@pytest.mark.parametrize("fmt", ["parquet", "mcap"])
def test_killed_while_a_run_is_written_then_rerun(tmp_path, fmt):
    """Issue 29, item 4: `bearing-sim dataset` (one worker) SIGKILLed, process group and
    all, while a run's file is being written (its temporary exists), at two instants of
    each format (KILLS); no file left counts as done unless it checks out, the rerun redoes
    exactly the runs not verified after the kill, and the final files equal an undisturbed
    sweep's."""
    from bearing_sim_ros.offline.dataset.run import verified

    spec_path = _spec(tmp_path, SMALL.replace("FORMAT", fmt))
    spec = load_spec(spec_path)
    ref = tmp_path / "ref"
    assert run_sweep(spec, ref, workers=1).done == len(spec.runs) == 8
    want = _tree(ref)
    cut = []
    for k, (after_done, delay) in enumerate(KILLS[fmt]):
        out = tmp_path / f"out{k}"
        cmd = [sys.executable, "-m", "bearing_sim_ros.cli", "dataset", str(spec_path),
               "--out", str(out), "--workers", "1", "--quiet"]
        proc = subprocess.Popen(cmd, cwd=ROOT, start_new_session=True,
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        end = time.monotonic() + 120
        runs = out / "runs"
        # wait until after_done runs are complete and the next one's temporary exists
        while time.monotonic() < end and not (
                len(list(runs.glob("*.json"))) >= after_done and list(runs.glob(".*tmp*"))):
            time.sleep(0.002)
        time.sleep(delay)
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait(timeout=30)
        time.sleep(0.5)  # the killed workers gone
        cut.append(bool(list(runs.glob(".*tmp*"))))  # a run's file was being written
        good = [r for r in spec.runs if verified(out, r) is not None]
        assert len(good) < len(spec.runs)
        done = subprocess.run(cmd[:-1], cwd=ROOT, capture_output=True, text=True,
                              timeout=600)
        assert done.returncode == 0, done.stderr
        assert (f"{len(good)} already done, {len(spec.runs) - len(good)} done now"
                in done.stdout), done.stdout
        assert _tree(out) == want
        assert not list(runs.glob(".*tmp*"))
    assert any(cut), cut  # at least one kill landed inside a run's file
