"""`bearing-sim export`: every channel, a time column, the impacts and the metadata, read back
with each format's own library."""

import csv
import json

import numpy as np
import pytest

from bearing_sim_ros import load_bag
from bearing_sim_ros.cli import main


@pytest.fixture(scope="module")
def bag(tmp_path_factory):
    out = tmp_path_factory.mktemp("src") / "bag"
    assert main(["record", "--duration", "0.5", "--set", "daq_rate=12000", "--set",
                 "sensor.enabled=true", "--out", str(out)]) == 0
    return out


def _check_samples(rec, t, columns):
    assert len(t) == len(rec)
    np.testing.assert_allclose(t, rec.t, rtol=0, atol=1e-12)
    for name in ("housing_accel", "shaft_accel", "n_lz", "clipped"):
        np.testing.assert_array_equal(np.asarray(columns[name]), getattr(rec, name))


def test_parquet(bag, tmp_path):
    import pyarrow.parquet as pq

    out = tmp_path / "r.parquet"
    assert main(["export", str(bag), "--format", "parquet", "--out", str(out)]) == 0
    rec, table = load_bag(bag), pq.read_table(out)
    _check_samples(rec, table["t"].to_numpy(), {n: table[n].to_numpy() for n in table.column_names})
    meta = json.loads(table.schema.metadata[b"bearing_sim"])
    assert meta["sample_rate_hz"] == 12000.0 and meta["units"]["housing_accel"] == "m/s^2"
    assert meta["metadata"]["parameters"]["radial_load"] == 100.0
    imp = pq.read_table(tmp_path / "r.parquet.impacts.parquet")
    np.testing.assert_array_equal(imp["force"].to_numpy(), rec.impacts["force"])


def test_csv(bag, tmp_path):
    out = tmp_path / "r.csv"
    assert main(["export", str(bag), "--format", "csv", "--out", str(out)]) == 0
    with open(out) as fh:
        rows = list(csv.DictReader(fh))
    rec = load_bag(bag)
    cols = {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}
    assert len(rows) == len(rec)
    np.testing.assert_allclose(cols["housing_accel"], rec.housing_accel, rtol=1e-6)
    meta = json.loads((tmp_path / "r.csv.meta.json").read_text())
    assert meta["sample_rate_hz"] == 12000.0
    with open(tmp_path / "r.csv.impacts.csv") as fh:
        assert len(list(csv.DictReader(fh))) == len(rec.impacts)


def test_wav_float32_at_the_daq_rate(bag, tmp_path):
    import soundfile as sf

    out = tmp_path / "r.wav"
    assert main(["export", str(bag), "--format", "wav", "--out", str(out)]) == 0
    frames, rate = sf.read(str(out), dtype="float32")
    rec = load_bag(bag)
    assert rate == 12000 and frames.shape == (len(rec), 2)
    assert sf.info(str(out)).subtype == "FLOAT"
    np.testing.assert_array_equal(frames[:, 0], rec.housing_accel)
    np.testing.assert_array_equal(frames[:, 1], rec.shaft_accel)


def test_hdf5_from_a_bag_and_from_an_npz(bag, tmp_path):
    import h5py

    out = tmp_path / "r.h5"
    assert main(["export", str(bag), "--format", "hdf5", "--out", str(out)]) == 0
    rec = load_bag(bag)
    with h5py.File(out) as f:
        _check_samples(rec, f["samples/t"][:], {n: f["samples"][n][:] for n in f["samples"]})
        assert f["samples/housing_accel"].attrs["unit"] == "m/s^2"
        np.testing.assert_array_equal(f["impacts/force"][:], rec.impacts["force"])
        assert json.loads(f.attrs["bearing_sim"])["sample_rate_hz"] == 12000.0
    npz, out2 = tmp_path / "s.npz", tmp_path / "s.h5"
    assert main(["simulate", "--duration", "0.005", "--out", str(npz)]) == 0
    assert main(["export", str(npz), "--format", "hdf5", "--out", str(out2)]) == 0
    with h5py.File(out2) as f, np.load(npz) as z:
        np.testing.assert_array_equal(f["samples/housing_disp"][:], z["housing_disp"])
        assert f.attrs["sample_rate_hz"] == 2e6


def test_export_never_overwrites_and_names_the_culprit(bag, tmp_path, capsys):
    side = tmp_path / "r.csv.impacts.csv"
    side.write_text("keep")
    assert main(["export", str(bag), "--format", "csv", "--out", str(tmp_path / "r.csv")]) == 2
    assert "exists" in capsys.readouterr().err and side.read_text() == "keep"
    assert not (tmp_path / "r.csv").exists()
    assert main(["export", str(tmp_path / "none"), "--format", "csv", "--out",
                 str(tmp_path / "x.csv")]) == 2
