"""A sweep on Dask distributed: the runs of a spec as tasks, skipped when their files check
out, the manifest written when every run is done or failed.

    run_sweep(load_spec("spec.yaml"), "out/", workers=2)              # a LocalCluster here
    run_sweep(spec, "out/", scheduler="tcp://10.0.0.5:8786")          # an existing cluster

The embedded cluster binds to 127.0.0.1 only (one single-threaded worker process per core by
default). Each task writes its own files (runs/<id>.*) and returns its sidecar record; the
client keeps nothing else, so memory stays bounded whatever the sweep's size. Resumable: a
rerun of the same spec into the same directory skips every run whose file and checksum
verify and redoes the rest (a failed run, a run lost with a worker or with the client).
Deterministic: a run's bytes depend on its parameters only, whatever the worker count or
the order of completion.
"""

from __future__ import annotations

import json
import os
import shutil
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Iterator

from ...errors import BearingSimError
from .manifest import write_manifest
from .run import RUNS, execute, fsync_dir, verified
from .spec import Spec

SPEC_FILE = "spec.yaml"
DIGEST_FILE = "dataset.json"


class DatasetError(BearingSimError):
    """A dataset directory that does not belong to this spec, or a cluster that fails."""


@dataclass
class SweepResult:
    root: Path
    total: int
    skipped: int
    done: int
    failed: int
    manifest: Path


def prepare(spec: Spec, root: Path) -> None:
    """Create the directory or check that it holds this spec's dataset; remove the
    temporary files of runs that were cut short."""
    root.mkdir(parents=True, exist_ok=True)
    digest_path = root / DIGEST_FILE
    if digest_path.exists():
        try:
            have = json.loads(digest_path.read_text()).get("digest")
        except ValueError:
            have = None
        if have != spec.digest:
            raise DatasetError(f"{root} holds a dataset of another spec (or a different "
                               "version of this one): use another --out directory")
    else:
        if any(root.iterdir()):
            raise DatasetError(f"{root} exists and is not a dataset directory: use an empty "
                               "or new --out directory")
        (root / SPEC_FILE).write_text(spec.text)
        digest_path.write_text(json.dumps({"digest": spec.digest, "runs": len(spec.runs)}))
    (root / RUNS).mkdir(exist_ok=True)
    remove_temporaries(root)


def remove_temporaries(root: Path) -> None:
    """The temporary files of runs cut short (a killed worker or client); called when no
    run of this sweep is being written (at the start and after the last task)."""
    runs = root / RUNS
    for p in runs.glob(".*.tmp-*"):
        shutil.rmtree(p, ignore_errors=True) if p.is_dir() else p.unlink(missing_ok=True)
    fsync_dir(runs)


@contextmanager
def _client(workers: int | None, scheduler: str | None) -> Iterator[Any]:
    """A dask Client: on an existing scheduler, or on a LocalCluster bound to 127.0.0.1."""
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise DatasetError("datasets need Dask distributed: pip install "
                           "'bearing_sim_ros[dataset]'") from None
    if scheduler:
        try:
            client = Client(scheduler, timeout="20s")
        except (OSError, TimeoutError) as e:
            raise DatasetError(f"cannot reach the Dask scheduler {scheduler}: {e}") from None
        try:
            yield client
        finally:
            client.close()
        return
    n = workers or os.cpu_count() or 1
    cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                           host="127.0.0.1", dashboard_address=None, scheduler_port=0,
                           silence_logs=50)
    client = Client(cluster)
    try:
        yield client
    finally:
        client.close()
        cluster.close()


def run_sweep(spec: Spec, root: str | Path, *, workers: int | None = None,
              scheduler: str | None = None, client: Any = None,
              progress: Callable[[int, int], None] | None = None) -> SweepResult:
    """Run every run of ``spec`` not yet done into ``root``; write the manifest."""
    root = Path(root)
    prepare(spec, root)
    todo, skipped = [], 0
    for run in spec.runs:
        if verified(root, run) is None:
            todo.append(run)
        else:
            skipped += 1
    done = failed = 0
    lost: dict[str, dict] = {}
    total = len(spec.runs)
    if progress:
        progress(skipped, total)
    if todo:
        from distributed import as_completed

        with (_client(workers, scheduler) if client is None else _given(client)) as c:
            futures = [c.submit(execute, run, str(root), key=f"bearing-sim-{spec.digest[:12]}-"
                                f"{run.run_id}", pure=False, retries=2) for run in todo]
            for fut in as_completed(futures):
                try:
                    record = fut.result()
                except Exception as e:  # noqa: BLE001 - the task itself broke (its worker
                    # died three times, or its sidecar could not be written): recorded
                    record = {"status": "failed", "reason": f"{type(e).__name__}: {e}"}
                    lost[fut.key.rsplit("-", 1)[-1]] = record
                if record["status"] == "ok":
                    done += 1
                else:
                    failed += 1
                if progress:
                    progress(skipped + done + failed, total)
                fut.release()
    remove_temporaries(root)  # a worker killed mid-run leaves its temporary file
    manifest = write_manifest(spec, root, lost)
    return SweepResult(root, total, skipped, done, failed, manifest)


@contextmanager
def _given(client: Any) -> Iterator[Any]:
    yield client


__all__ = ["DatasetError", "SweepResult", "prepare", "remove_temporaries", "run_sweep"]
