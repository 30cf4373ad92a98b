"""Open a dataset for training code: the manifest as an Arrow table, each run as numpy.

    from bearing_sim_ros import open_dataset
    ds = open_dataset("datasets/cwru_like")
    table = ds.manifest                       # pyarrow.Table, one row per run
    for run in ds.runs(status="ok"):          # RunData, in run order
        x, y = run.samples["housing_accel"], run.labels["fault_type"]
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterator

import numpy as np

from ...errors import StreamError
from .manifest import MANIFEST


@dataclass
class RunData:
    run_id: str
    samples: dict[str, np.ndarray]     # sample, t, housing_accel, shaft_accel, n_lz, clipped
    impacts: dict[str, np.ndarray]     # t, ball, force, x_cmax, velocity, duration
    labels: dict[str, Any]
    parameters: dict[str, Any]
    sample_rate_hz: float


class Dataset:
    def __init__(self, root: str | Path) -> None:
        import pyarrow.parquet as pq

        self.root = Path(root)
        path = self.root / MANIFEST
        if not path.exists():
            raise StreamError(f"{self.root} has no {MANIFEST}: not a dataset, or its sweep has "
                              "not finished (rerun `bearing-sim dataset` to complete it)")
        self.manifest = pq.read_table(path)

    def __len__(self) -> int:
        return self.manifest.num_rows

    def run_ids(self, status: str | None = "ok") -> list[str]:
        ids = self.manifest.column("run_id").to_pylist()
        st = self.manifest.column("status").to_pylist()
        return [i for i, s in zip(ids, st) if status is None or s == status]

    def runs(self, status: str | None = "ok") -> Iterator[RunData]:
        for run_id in self.run_ids(status):
            yield self.load(run_id)

    def _labels(self, run_id: str) -> dict[str, Any]:
        from .manifest import LABELS
        i = self.manifest.column("run_id").to_pylist().index(run_id)
        return {k: self.manifest.column(k)[i].as_py() for k in LABELS}

    def load(self, run_id: str) -> RunData:
        """One run's samples and impacts as numpy arrays, with its labels and parameters."""
        ids = self.manifest.column("run_id").to_pylist()
        if run_id not in ids:
            raise StreamError(f"{run_id} is not a run of {self.root}")
        file = self.root / self.manifest.column("file")[ids.index(run_id)].as_py()
        if file.is_dir():
            from ..load import load_bag
            rec = load_bag(file)
            meta = {"labels": self._labels(run_id), "parameters": rec.info.get("parameters", {}),
                    "sample_rate_hz": rec.rate}
            samples = {"sample": np.arange(len(rec), dtype=np.int64), "t": rec.t,
                       "housing_accel": rec.housing_accel, "shaft_accel": rec.shaft_accel,
                       "n_lz": rec.n_lz, "clipped": rec.clipped}
            impacts = {"t": rec.impact_stamps_ns * 1e-9,
                       **{n: rec.impacts[n] for n in rec.impacts.dtype.names}}
        else:
            import pyarrow.parquet as pq
            pf = pq.ParquetFile(file)
            table = pf.read()
            kv = pf.metadata.metadata or {}  # the file's key-value metadata (run.py)
            meta = json.loads(kv[b"bearing_sim.run"])
            samples = {n: table.column(n).to_numpy() for n in table.column_names}
            impacts = {k: np.asarray(v) for k, v in
                       json.loads(kv[b"bearing_sim.impacts"]).items()}
        return RunData(run_id, samples, impacts, meta.get("labels", {}),
                       meta.get("parameters", {}), float(meta["sample_rate_hz"]))


def open_dataset(root: str | Path) -> Dataset:
    """The dataset written by ``bearing-sim dataset`` into ``root``."""
    return Dataset(root)


__all__ = ["Dataset", "RunData", "open_dataset"]
