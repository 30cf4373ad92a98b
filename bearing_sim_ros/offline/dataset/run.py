"""One run of a dataset: the scenario's stream written to one file, atomically, in chunks.

Parquet (default): one row group per ROW_GROUP samples (memory per run bounded whatever the
duration) with the columns ``sample`` (index from 0), ``t`` (s), ``housing_accel``,
``shaft_accel`` (m/s^2, float32 as on the stream), ``n_lz``, ``clipped``; the impacts and the
run's description (id, labels, every parameter, rate) are the file's key-value metadata
``bearing_sim.impacts`` and ``bearing_sim.run`` (JSON). MCAP: the run's bag (a directory), as
``bearing-sim record`` writes it. Nothing in a file depends on the clock or the machine, so
the same run gives the same bytes. A run is written under a temporary name and renamed when
complete; its sidecar ``<run>.json`` (written the same way, last) records the checksum that
a rerun verifies.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import time
from pathlib import Path
from typing import Any

import numpy as np

from ...config.scenario import scenario_from_flat
from ...stream.contract import IMPACT_FIELDS
from ...stream.sample_stream import SampleStream
from .spec import Run

#: fault injection for the resilience tests (docs/dataset.md): run ids, comma-separated,
#: that fail as a broken run would
FAIL_ENV = "BEARING_SIM_DATASET_FAIL"
#: samples per Parquet row group (about 1 s at 51.2 kHz; 1.3 MB per group)
ROW_GROUP = 65536
RUNS = "runs"


def fsync_dir(path: Path) -> None:
    """Make a rename in ``path`` durable."""
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def sidecar_path(root: Path, run: Run) -> Path:
    return root / RUNS / (run.run_id + ".json")


def data_path(root: Path, run: Run) -> Path:
    return root / RUNS / run.file_name


def checksum(path: Path) -> str:
    """sha256 of a file, or of a directory's files (names and contents, sorted)."""
    h = hashlib.sha256()
    files = sorted(p for p in path.rglob("*") if p.is_file()) if path.is_dir() else [path]
    for f in files:
        if path.is_dir():
            h.update(str(f.relative_to(path)).encode() + b"\0")
        with open(f, "rb") as fh:
            for block in iter(lambda: fh.read(1 << 20), b""):
                h.update(block)
    return h.hexdigest()


def _write_json(path: Path, doc: dict) -> None:
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    with open(tmp, "w") as fh:
        json.dump(doc, fh, sort_keys=True, indent=1, default=str)
        fh.flush()
        os.fsync(fh.fileno())
    os.replace(tmp, path)
    fsync_dir(path.parent)


def _description(run: Run, rate: float, samples: int) -> dict[str, Any]:
    return {"run_id": run.run_id, "labels": run.labels, "parameters": run.flat,
            "duration_s": run.duration, "sample_rate_hz": rate, "samples": samples,
            "format": run.format}


def _parquet(run: Run, tmp: Path) -> int:
    import pyarrow as pa
    import pyarrow.parquet as pq

    sc = scenario_from_flat(run.flat)
    model, daq, node = sc.model, sc.daq, sc.node
    stream = SampleStream(model, daq, max_block_samples=node.max_block_samples, origin_ns=0)
    rate = float(stream.rate)
    schema = pa.schema([("sample", pa.int64()), ("t", pa.float64()),
                        ("housing_accel", pa.float32()), ("shaft_accel", pa.float32()),
                        ("n_lz", pa.uint8()), ("clipped", pa.uint8())])
    impacts: dict[str, list] = {"t": [], **{name: [] for name, _, _ in IMPACT_FIELDS}}
    chunk_steps = max(1, int(round(node.chunk_period / model.dt)))
    want = int(round(run.duration * rate))
    pending: list[np.ndarray] = []
    have = written = 0
    with pq.ParquetWriter(tmp, schema, compression="zstd") as writer:
        def flush(rows: np.ndarray) -> None:
            nonlocal written
            idx = np.arange(written, written + rows.shape[0], dtype=np.int64)
            writer.write_table(pa.table({
                "sample": idx, "t": idx / rate, "housing_accel": rows["housing_accel"],
                "shaft_accel": rows["shaft_accel"], "n_lz": rows["n_lz"],
                "clipped": rows["clipped"]}, schema=schema))
            written += rows.shape[0]

        for blocks, imps in stream.run(run.duration, chunk_steps):
            if written >= want:
                break
            for b in blocks:
                pending.append(b.rows)
                have += b.rows.shape[0]
            for i in imps:
                impacts["t"].append(i.stamp_ns * 1e-9)
                for name, _, _ in IMPACT_FIELDS:
                    impacts[name].append(i.rows[name][0].item())
            while have >= ROW_GROUP or (have and written + have >= want):
                rows = np.concatenate(pending)
                take = min(ROW_GROUP, want - written, rows.shape[0])
                flush(rows[:take])
                rest = rows[take:]
                pending, have = ([rest] if rest.shape[0] else []), rest.shape[0]
                if written >= want:
                    pending, have = [], 0
                    break
        end_t = want / rate
        keep = [k for k, t in enumerate(impacts["t"]) if t < end_t]
        impacts = {k: [v[j] for j in keep] for k, v in impacts.items()}
        writer.add_key_value_metadata({
            "bearing_sim.run": json.dumps(_description(run, rate, written), sort_keys=True,
                                          default=str),
            "bearing_sim.impacts": json.dumps(impacts, sort_keys=True)})
    return written


def _mcap(run: Run, tmp: Path) -> int:
    """The run's bag, written as <tmp>/<run id> (the bag's files take its name) and moved
    to ``tmp`` itself."""
    from ..record import generate

    tmp.mkdir()
    bag = tmp / run.run_id
    samples = generate(bag, scenario_from_flat(run.flat), run.duration).samples
    for p in bag.iterdir():
        os.replace(p, tmp / p.name)
    bag.rmdir()
    return samples


def execute(run: Run, root: str) -> dict[str, Any]:
    """Write one run under ``root`` (runs/<id>.parquet or runs/<id>/ and runs/<id>.json);
    returns its sidecar record. A failure is recorded (status 'failed', the reason) and
    leaves no data file: the sweep goes on."""
    root_p = Path(root)
    final, side = data_path(root_p, run), sidecar_path(root_p, run)
    tmp = final.with_name(f".{final.name}.tmp-{os.getpid()}-{time.monotonic_ns()}")
    t0 = time.perf_counter()
    record: dict[str, Any] = {"run_id": run.run_id, "file": str(final.relative_to(root_p)),
                              "labels": run.labels}
    try:
        if run.run_id in os.environ.get(FAIL_ENV, "").split(","):
            raise RuntimeError(f"failure injected by {FAIL_ENV}")
        samples = (_parquet if run.format == "parquet" else _mcap)(run, tmp)
        if tmp.is_file():
            with open(tmp, "rb") as fh:
                os.fsync(fh.fileno())
        if final.exists():  # a run done twice (a lost worker's task rerun): the same bytes
            shutil.rmtree(final) if final.is_dir() else final.unlink()
        os.replace(tmp, final)
        fsync_dir(final.parent)
        record.update(status="ok", reason="", samples=samples, checksum=checksum(final))
    except Exception as e:  # noqa: BLE001 - any failure of one run is recorded, not raised
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True) if tmp.is_dir() else tmp.unlink()
        record.update(status="failed", reason=f"{type(e).__name__}: {e}", samples=0,
                      checksum="")
    record["seconds"] = round(time.perf_counter() - t0, 3)
    _write_json(side, record)
    return record


def verified(root: Path, run: Run) -> dict[str, Any] | None:
    """The sidecar of a run whose file checks out (exists, same checksum), else None."""
    side, final = sidecar_path(root, run), data_path(root, run)
    try:
        record = json.loads(side.read_text())
    except (OSError, ValueError):
        return None
    if record.get("status") != "ok" or not final.exists():
        return None
    if checksum(final) != record.get("checksum"):
        return None
    return record


__all__ = ["ROW_GROUP", "RUNS", "checksum", "data_path", "execute", "sidecar_path", "verified"]
