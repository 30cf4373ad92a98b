"""``bearing-sim export``: a bag or a simulate .npz to Parquet, CSV, WAV or HDF5.

Every channel with a time column, the impacts, and the stream's metadata (rate, units,
parameters) where the format holds it:

| format | samples | impacts | metadata |
|---|---|---|---|
| parquet | FILE: t + every channel | FILE.impacts.parquet | schema metadata (JSON) |
| csv | FILE: t + every channel | FILE.impacts.csv | FILE.meta.json |
| wav | FILE: float32 at the DAQ rate, housing + shaft | FILE.impacts.csv | FILE.meta.json |
| hdf5 | /samples/<channel>, /samples/t | /impacts/<field> | attributes of / (JSON) |

Every file is written beside its name and renamed when complete. pyarrow, soundfile and h5py
are optional extras (``pip install 'bearing_sim_ros[export]'``).
"""

from __future__ import annotations

import csv
import json
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import BearingSimError, StreamError, WriteError
from ..stream import contract

FORMATS = ("parquet", "csv", "wav", "hdf5")
_EXTRA = {"parquet": "pyarrow", "wav": "soundfile", "hdf5": "h5py"}


@dataclass
class ExportData:
    rate: float                      # Hz
    t: np.ndarray                    # s from the first sample
    channels: dict[str, np.ndarray]  # name -> samples
    units: dict[str, str]
    impacts: dict[str, np.ndarray]   # t (s, same origin as t) and every impact field
    metadata: dict                   # stream_info (bag) or the simulate file's parameters


def from_source(source: str | Path, progress=None) -> ExportData:
    """The recording of a bag directory or a simulate .npz."""
    p = Path(source)
    if p.is_dir():
        from .load import load_bag

        rec = load_bag(p, progress)
        if not len(rec):
            raise StreamError(f"{p} holds no samples")
        t0 = int(rec.stamps_ns[0])
        units = {n: u for n, _, u in contract.BLOCK_FIELDS}
        imp = {"t": (rec.impact_stamps_ns - t0) * 1e-9}
        imp.update({n: np.asarray(rec.impacts[n]) for n in rec.impacts.dtype.names})
        return ExportData(rec.rate, rec.t, {n: getattr(rec, n) for n, _, _ in
                                             contract.BLOCK_FIELDS},
                          units, imp, rec.info)
    if p.suffix == ".npz" and p.is_file():
        from .npz import IMPACT_KEYS, STEP_KEYS, read_npz

        z, params = read_npz(p)
        dt = float(z["dt"])
        names = [k for k, _ in STEP_KEYS if k != "t" and k in z and z[k].size]
        units = {"housing_accel": "m/s^2", "shaft_accel": "m/s^2", "housing_disp": "m",
                 "shaft_disp": "m", "housing_vel": "m/s", "shaft_vel": "m/s", "n_lz": "1",
                 "cage_angle": "rad", "squeeze_damping": "N s/m"}
        imp = {k.replace("impact_", ""): z[k] for k, _ in IMPACT_KEYS}
        return ExportData(1.0 / dt, z["t"] - z["t"][0], {n: z[n] for n in names},
                          {n: units[n] for n in names}, imp,
                          {"sample_rate_hz": 1.0 / dt, "parameters": params.to_flat(),
                           "source": "bearing-sim simulate"})
    raise BearingSimError(f"{p} is neither a bag directory nor a bearing-sim simulate .npz")


def require_extra(fmt: str):
    name = _EXTRA.get(fmt)
    if name is None:
        return None
    try:
        return __import__(name)
    except ImportError:
        raise BearingSimError(f"--format {fmt} needs {name}: pip install "
                              f"'bearing_sim_ros[export]' (or .venv/bin/pip install {name})") \
            from None


def sidecars(out: Path, fmt: str) -> list[Path]:
    """The files written besides ``out``."""
    if fmt == "parquet":
        return [out.with_name(out.name + ".impacts.parquet")]
    if fmt in ("csv", "wav"):
        return [out.with_name(out.name + ".impacts.csv"), out.with_name(out.name + ".meta.json")]
    return []


def export(data: ExportData, fmt: str, out: Path) -> list[Path]:
    """Write ``data`` in ``fmt`` to ``out`` (and its sidecars); the paths written."""
    mod = require_extra(fmt)
    meta = {"sample_rate_hz": data.rate, "units": data.units, "metadata": data.metadata,
            "time_column": "t (s from the first sample)"}
    jobs = [(out, lambda tmp: _WRITERS[fmt](mod, data, meta, tmp))]
    side = sidecars(out, fmt)
    if fmt == "parquet":
        jobs.append((side[0], lambda tmp: _parquet_table(mod, data.impacts, {}, tmp)))
    elif fmt in ("csv", "wav"):
        jobs.append((side[0], lambda tmp: _csv(data.impacts, tmp)))
        jobs.append((side[1], lambda tmp: tmp.write_text(json.dumps(meta, indent=1,
                                                                    default=_plain))))
    done = []
    try:
        for path, write in jobs:
            tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
            try:
                write(tmp)
                os.replace(tmp, path)
            finally:
                tmp.unlink(missing_ok=True)
            done.append(path)
    except OSError as e:
        for path in done:
            path.unlink(missing_ok=True)
        raise WriteError(f"cannot write {out}: {e.strerror}; nothing was written") from None
    return done


def _plain(o):
    if isinstance(o, np.generic):
        return o.item()
    raise TypeError(type(o))


def _parquet_table(pa, columns: dict[str, np.ndarray], meta: dict, path: Path) -> None:
    import pyarrow.parquet as pq

    table = pa.table({k: np.asarray(v) for k, v in columns.items()})
    if meta:
        table = table.replace_schema_metadata(
            {"bearing_sim": json.dumps(meta, default=_plain)})
    pq.write_table(table, path)


def _parquet(pa, data: ExportData, meta: dict, path: Path) -> None:
    _parquet_table(pa, {"t": data.t, **data.channels}, meta, path)


def _csv(columns: dict[str, np.ndarray], path: Path) -> None:
    names = list(columns)
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(names)
        for row in zip(*(columns[n].tolist() for n in names)):
            w.writerow(row)


def _csv_samples(mod, data: ExportData, meta: dict, path: Path) -> None:
    _csv({"t": data.t, **data.channels}, path)


def _wav(sf, data: ExportData, meta: dict, path: Path) -> None:
    rate = int(round(data.rate))
    if abs(rate - data.rate) > 1e-6 * data.rate:
        raise BearingSimError(f"WAV needs an integer sample rate; this stream's is "
                              f"{data.rate:g} Hz")
    accel = [n for n in ("housing_accel", "shaft_accel") if n in data.channels]
    frames = np.stack([np.asarray(data.channels[n], dtype=np.float32) for n in accel], axis=1)
    sf.write(str(path), frames, rate, subtype="FLOAT", format="WAV")


def _hdf5(h5py, data: ExportData, meta: dict, path: Path) -> None:
    with h5py.File(path, "w") as f:
        s = f.create_group("samples")
        s.create_dataset("t", data=data.t, compression="gzip")
        for n, a in data.channels.items():
            d = s.create_dataset(n, data=a, compression="gzip")
            d.attrs["unit"] = data.units.get(n, "")
        g = f.create_group("impacts")
        for n, a in data.impacts.items():
            g.create_dataset(n, data=np.asarray(a))
        f.attrs["sample_rate_hz"] = data.rate
        f.attrs["bearing_sim"] = json.dumps(meta, default=_plain)


_WRITERS = {"parquet": _parquet, "csv": _csv_samples, "wav": _wav, "hdf5": _hdf5}
