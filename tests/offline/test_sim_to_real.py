"""The sim-to-real benchmark in small (issue 26, item 4; benchmarks/sim_to_real.py): a
dataset of the calibrated rig built with `bearing-sim dataset`, the standard features, a
classifier trained on the simulated windows only, every real record of ../shared/data/cwru
classified. What the small version can check is the pipeline and the simulator against
itself; the figures on the real records are the benchmark's (docs/validation.md)."""

import sys
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("sklearn")
ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT.parent / "shared" / "data" / "cwru"
sys.path.insert(0, str(ROOT / "benchmarks"))
SPEC = """description: sim-to-real, small
base: {root}/config/cwru_6205_normal.yaml
set: {{daq_rate: 12000.0, defect.depth: 0.2794e-3, inner_defect.depth: 0.2794e-3,
      ball_defect.depth: 0.2794e-3, ball_defect.axis_sweep: 1.0, ball_defect.roughness: 0.0175}}
duration: 1.0
format: parquet
seed: 7
repeats: 2
sweep:
  fault: [healthy, outer_race, inner_race, rolling_element]
  fault_size: [0.5334e-3]
  speed_rpm: [1797.0]
"""


@pytest.mark.skipif(not DATA.is_dir(), reason=f"{DATA} is not here")
def test_the_pipeline_trains_on_the_simulator_and_votes_every_real_record(tmp_path):
    import sim_to_real as s2r

    spec = tmp_path / "spec.yaml"
    spec.write_text(SPEC.format(root=ROOT))
    s2r.build_dataset(spec, tmp_path / "ds", workers=1)
    X, y, rep, runs = s2r.simulated(tmp_path / "ds", 4096)
    assert set(y) == set(s2r.CLASSES) and len(set(runs)) == 8 and set(rep) == {0, 1}
    assert np.all(np.isfinite(X))
    records = s2r.real(DATA, 4096)
    assert set(records) == set(s2r.RECORDS)
    # 29 windows of 4096 samples in a 12 kHz record, 14 in the 48 kHz baseline decimated by 4
    assert all(len(F) >= 14 and np.all(np.isfinite(F)) for F, _ in records.values())
    res = s2r.evaluate(X, y, rep, records, quiet=True)
    # the simulator against itself: the second repeat's windows (own seeds, and its own ball
    # set: another bearing of the lot) are named right, three in four at least against the
    # one in four of chance (the full benchmark: 94.5 % of 600 windows; this one 14 of 16)
    assert res["sim_accuracy"] >= 0.75
    assert set(res["votes"]) == set(s2r.RECORDS)
    assert 0.0 <= res["real_accuracy"] <= 1.0
    # the figure without the record unlike every other: the other records' windows right
    # over their windows, from each record's share right
    n = {name: len(F) for name, (F, _) in records.items()}
    like = [name for name in records if name not in s2r.UNLIKE]
    assert set(s2r.UNLIKE) <= set(records)
    expected = sum(res["votes"][k][2] * n[k] for k in like) / sum(n[k] for k in like)
    assert abs(res["real_accuracy_like"] - expected) < 1e-12


def test_a_draw_is_the_spec_with_its_seed_and_an_absolute_base(tmp_path):
    """--draws: each dataset's spec is the benchmark's with another seed, its base made
    absolute so that it can be written elsewhere; everything else as it was."""
    import sim_to_real as s2r
    import yaml

    spec = ROOT / "config" / "datasets" / "cwru_sim_to_real.yaml"
    path = s2r.draw_spec(spec, 2031, tmp_path / "draw")
    got, given = yaml.safe_load(path.read_text()), yaml.safe_load(spec.read_text())
    assert got["seed"] == 2031 and Path(got["base"]).is_absolute()
    assert Path(got["base"]) == (spec.parent / given["base"]).resolve()
    assert Path(got["base"]).is_file()
    assert {k: v for k, v in got.items() if k not in ("seed", "base")} == {
        k: v for k, v in given.items() if k not in ("seed", "base")}


def test_a_block_given_with_set_goes_over_the_spec_and_a_bad_one_exits_2(tmp_path):
    """--set NAME=VALUE: the value over the spec's `set` (the rest as it was); a name the
    dataset does not know ends the benchmark with the dataset's exit 2 and its message, no
    traceback."""
    import subprocess
    import sys

    import sim_to_real as s2r
    import yaml

    spec = ROOT / "config" / "datasets" / "cwru_sim_to_real.yaml"
    sets = {"transmission.mode_reading": "absolute", "ball_defect.roughness": 0.01}
    got = yaml.safe_load(s2r.draw_spec(spec, None, tmp_path / "d", sets).read_text())
    given = yaml.safe_load(spec.read_text())
    assert got["seed"] == given["seed"]
    assert got["set"] == {**given["set"], **sets}
    p = subprocess.run([sys.executable, str(ROOT / "benchmarks" / "sim_to_real.py"), "--out",
                        str(tmp_path / "ds"), "--set", "transmission.mode_readin=absolute"],
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 2, p.stderr
    assert "mode_readin" in p.stderr and "Traceback" not in p.stderr


def test_the_gaps_name_the_features_a_record_has_outside_its_class():
    """gaps(): a record's median window against the 2.5-97.5 percentiles of its own class's
    simulated windows, feature by feature; only those outside, with the share of simulated
    windows below the median (0 or 1 past the whole range); another class's windows do not
    count."""
    import sim_to_real as s2r

    rng = np.random.default_rng(3)
    sim = rng.uniform(0.0, 1.0, (1000, 3))
    X = np.vstack([sim, sim + 10.0])
    y = np.array(["healthy"] * 1000 + ["outer race"] * 1000)
    inside = np.tile([0.5, 0.5, 0.5], (9, 1))
    past = np.tile([0.5, 1.5, -0.01], (9, 1))  # feature b above its range, c just below
    found = s2r.gaps(X, y, {"in": (inside, "healthy"), "out": (past, "healthy"),
                            "other": (inside + 10.0, "outer race"),
                            "wrong class": (inside, "outer race")}, ("a", "b", "c"))
    assert found["in"] == [] and found["other"] == []
    (b, med_b, lo_b, hi_b, below_b), (c, med_c, _, _, below_c) = found["out"]
    assert (b, c) == ("b", "c") and med_b == 1.5 and med_c == -0.01
    assert lo_b == pytest.approx(0.025, abs=0.02) and hi_b == pytest.approx(0.975, abs=0.02)
    assert below_b == 1.0 and below_c == 0.0
    assert [r[0] for r in found["wrong class"]] == ["a", "b", "c"]


def test_the_record_table_gives_each_draws_windows_right_and_marks_a_wrong_vote():
    """record_table(): per record and draw the windows right (share x the record's windows,
    rounded), ``*`` where the vote is wrong, and the draws whose vote is right."""
    import sim_to_real as s2r

    votes = [{"a": ("healthy", "healthy", 1.0), "b": ("outer race", "ball", 3 / 29)},
             {"a": ("healthy", "ball", 5 / 14), "b": ("outer race", "outer race", 28 / 29)}]
    rows = s2r.record_table([7, 8], votes, {"a": 14, "b": 29}).split("\n")
    assert rows[0].split() == ["record", "true", "7", "8", "voted", "right"]
    assert rows[1].split() == ["a", "healthy", "14/14", "5/14*", "1", "of", "2"]
    assert rows[2].split() == ["b", "outer", "race", "3/29*", "28/29", "1", "of", "2"]


def test_without_leaves_the_named_features_out_and_refuses_an_unknown_one(tmp_path):
    """--without NAMES: the simulated and the real windows lose the same columns, the names
    follow; a name that is not a feature (or leaving out all of them) ends the benchmark
    with exit 2 and its message."""
    import subprocess
    import sys

    import sim_to_real as s2r

    from bearing_sim_ros.monitor.features import FEATURES

    X = np.arange(2 * len(FEATURES), dtype=float).reshape(2, -1)
    records = {"r": (X + 100.0, "healthy")}
    Xw, rw, names = s2r.without(X, records, FEATURES, ("log_rms", "band_5"))
    assert names == tuple(n for n in FEATURES if n not in ("log_rms", "band_5"))
    keep = [FEATURES.index(n) for n in names]
    np.testing.assert_array_equal(Xw, X[:, keep])
    np.testing.assert_array_equal(rw["r"][0], X[:, keep] + 100.0)
    with pytest.raises(ValueError, match="log_rsm"):
        s2r.without(X, records, FEATURES, ("log_rsm",))
    with pytest.raises(ValueError, match="every feature"):
        s2r.without(X, records, FEATURES, FEATURES)
    p = subprocess.run([sys.executable, str(ROOT / "benchmarks" / "sim_to_real.py"), "--out",
                        str(tmp_path / "ds"), "--without", "log_rsm"],
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 2 and "log_rsm" in p.stderr and "Traceback" not in p.stderr
    assert not (tmp_path / "ds").exists()
