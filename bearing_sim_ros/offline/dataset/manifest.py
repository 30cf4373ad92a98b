"""The manifest of a dataset: one row per run (Parquet), in run order.

Columns: ``run_id``, ``status`` (ok, failed, pending), ``reason`` (of a failure), ``file``
(relative to the dataset), ``samples``, ``checksum`` (sha256 of the file), the labels
(``fault_type``, ``fault_size`` (m), ``fault_location`` (deg, or the ball number for a ball
defect), ``speed_rpm``, ``radial_load``, ``daq_rate``, ``sensor_seed``, ``slip_seed``,
``repeat``) and every parameter of the run as ``param.<name>`` (lists as JSON text). Nothing
in it depends on the clock: the same dataset gives the same manifest.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

from ... import specs
from ...config.scenario import scenario_from_flat
from .run import fsync_dir, sidecar_path
from .spec import Spec

MANIFEST = "manifest.parquet"
LABELS = ("fault_type", "fault_size", "fault_location", "speed_rpm", "radial_load", "daq_rate",
          "sensor_seed", "slip_seed", "repeat")


def _plain(v: Any) -> Any:
    return json.dumps(list(v)) if isinstance(v, tuple) else v


def manifest_rows(spec: Spec, root: Path, lost: dict[str, dict] | None = None
                  ) -> list[dict[str, Any]]:
    """The rows from the runs' sidecars (``lost``: runs whose task broke without one)."""
    rows = []
    for run in spec.runs:
        try:
            rec = json.loads(sidecar_path(root, run).read_text())
        except (OSError, ValueError):
            rec = (lost or {}).get(run.run_id, {"status": "pending", "reason": "",
                                                "samples": 0, "checksum": ""})
        sc = scenario_from_flat(run.flat)
        params = {**specs.to_flat(sc.model), **specs.to_flat(sc.daq), **specs.to_flat(sc.node)}
        row = {"run_id": run.run_id, "status": rec.get("status", "pending"),
               "reason": rec.get("reason", ""), "file": f"runs/{run.file_name}",
               "samples": int(rec.get("samples", 0)), "checksum": rec.get("checksum", "")}
        row.update({k: run.labels[k] for k in LABELS})
        row.update({f"param.{k}": _plain(v) for k, v in params.items()})
        rows.append(row)
    return rows


def write_manifest(spec: Spec, root: Path, lost: dict[str, dict] | None = None) -> Path:
    """Write manifest.parquet atomically from the runs' sidecars."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    rows = manifest_rows(spec, root, lost)
    table = pa.Table.from_pylist(rows)
    path = root / MANIFEST
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    pq.write_table(table, tmp, compression="zstd")
    with open(tmp, "rb") as fh:
        os.fsync(fh.fileno())
    os.replace(tmp, path)
    fsync_dir(root)
    return path


__all__ = ["LABELS", "MANIFEST", "manifest_rows", "write_manifest"]
