"""Datasets at scale: parameter sweeps run on Dask distributed (``bearing-sim dataset``).

- ``spec``: the spec file, expanded into runs and validated before any run;
- ``run``: one run written to one file atomically, in chunks, with its checksum;
- ``sweep``: the runs as Dask tasks (LocalCluster on 127.0.0.1 or an existing scheduler),
  resumable and deterministic;
- ``manifest``: one Parquet row per run: labels, every parameter, file, checksum, status;
- ``reader``: ``open_dataset`` for training code.
"""

from __future__ import annotations

from .reader import Dataset, RunData, open_dataset
from .spec import Spec, SpecError, load_spec
from .sweep import DatasetError, SweepResult, run_sweep

__all__ = ["Dataset", "DatasetError", "RunData", "Spec", "SpecError", "SweepResult",
           "load_spec", "open_dataset", "run_sweep"]
