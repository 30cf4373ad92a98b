"""Real recordings in, the monitor's analysis out (issue 14, item 5): the CWRU rig's four
records in ../shared/data/cwru/ (README there), and the .mat, .npz, WAV and CSV readers."""

from pathlib import Path

import numpy as np
import pytest

from bearing_sim_ros.cli import main
from bearing_sim_ros.offline.recordings import G, analyze_recording, read_recording
from bearing_sim_ros.physics.parameters import ModelParameters

CWRU_DIR = Path(__file__).resolve().parents[3] / "shared" / "data" / "cwru"
#: the CWRU drive-end bearing, SKF 6205, at the records' 1797 rpm
CWRU = ModelParameters().with_updates({"bearing.n_balls": 9, "bearing.ball_diameter": 7.94e-3,
                                       "bearing.pitch_diameter": 39.04e-3,
                                       "speed_rpm": 1797.0})
RECORDS = {"1797_Normal.npz": (48000.0, "healthy"),
           "1797_OR@6_7_DE12.npz": (12000.0, "outer race"),
           "1797_IR_7_DE12.npz": (12000.0, "inner race")}
PARAMS = ("--set", "speed_rpm=1797", "--set", "bearing.n_balls=9", "--set",
          "bearing.ball_diameter=7.94e-3", "--set", "bearing.pitch_diameter=39.04e-3")


@pytest.fixture(autouse=True, scope="module")
def _cwru_records():
    """The records are part of the test set-up (CI has ../shared beside the clone): their
    absence is a failure, not a skip."""
    assert CWRU_DIR.is_dir(), f"{CWRU_DIR} is missing: the CWRU records belong beside the repo"


@pytest.mark.parametrize("name", sorted(RECORDS))
def test_the_monitor_names_the_real_records(name):
    """Normal: healthy; outer race at 6:00: outer race; inner race: inner race, each with
    strong evidence (the first line >= 30x the envelope floor) from the whole record."""
    rate, fault = RECORDS[name]
    rec = read_recording(CWRU_DIR / name, rate=rate)
    assert rec.channel == "DE" and rec.rate == rate
    report, _ = analyze_recording(rec, CWRU)
    d = report.diagnosis
    assert d.fault == fault, d.summary()
    if fault != "healthy":
        assert d.strong and d.score >= 30


def test_the_ball_record_is_reported_with_its_weak_evidence(capsys):
    """The 0.007 in ball fault is known to be weakly visible in this data set (README): the
    monitor does not claim it. Its own lines (2 BSF, 2 BSF +- FTF, FTF, BSF) are printed
    with their ratios; whatever it names, the evidence is marked weak (< 30x the floor)."""
    rec = read_recording(CWRU_DIR / "1797_B_7_DE12.npz", rate=12000.0)
    report, _ = analyze_recording(rec, CWRU)
    d = report.diagnosis
    assert not d.strong
    ball = d.evidence["rolling element"]
    assert [ln.name for ln in ball] == ["2 BSF", "2 BSF - FTF", "2 BSF + FTF", "FTF", "BSF"]
    assert main(["analyze", str(CWRU_DIR / "1797_B_7_DE12.npz"), "--rate", "12000",
                 *PARAMS]) == 0
    out = capsys.readouterr().out
    assert "rolling element  2 BSF" in out and ("weak evidence" in out or "HEALTHY" in out)


def test_the_cli_on_a_real_record(capsys):
    """`bearing-sim analyze FILE --rate HZ --set ...`: the report names the record, the
    bearing and the fault type; rms, kurtosis and crest factor of the real signal (in g in the
    file, m/s^2 in the report: 6.6 m/s^2 rms for OR@6)."""
    assert main(["analyze", str(CWRU_DIR / "1797_OR@6_7_DE12.npz"), "--rate", "12000",
                 *PARAMS]) == 0
    out = capsys.readouterr().out
    assert "channel DE, 121,991 samples at 12000 Hz" in out
    assert "fault type: OUTER RACE" in out
    rec = read_recording(CWRU_DIR / "1797_OR@6_7_DE12.npz", rate=12000.0)
    assert np.sqrt(np.mean(rec.accel ** 2)) == pytest.approx(6.6, abs=0.1)


def _signal(seconds=2.0, rate=12000.0):
    """A simulated outer-race record through the stream (CWRU bearing, sensor on)."""
    import tempfile

    from bearing_sim_ros.config.scenario import scenario_from_flat
    from bearing_sim_ros.offline.load import load_bag
    from bearing_sim_ros.offline.record import generate

    d = Path(tempfile.mkdtemp()) / "bag"
    flat = {**{k: v for k, v in CWRU.to_flat().items() if k.startswith("bearing.")},
            "speed_rpm": 1797.0, "daq_rate": rate, "sensor.enabled": True,
            "defect.angle_deg": 0.0}
    generate(d, scenario_from_flat(flat), seconds)
    return load_bag(d).housing_accel.astype(np.float64), rate


def test_wav_csv_mat_round_trips(tmp_path, capsys):
    """The same simulated outer-race signal written as WAV (rate in the file), CSV (a t
    column), CWRU-style .mat (in g, with its RPM) and .npz: each read back to the same
    samples and named outer race."""
    import soundfile as sf
    from scipy import io

    x, rate = _signal()
    sf.write(tmp_path / "r.wav", x.astype(np.float32), int(rate), subtype="FLOAT")
    t = np.arange(x.size) / rate
    with open(tmp_path / "r.csv", "w") as fh:
        fh.write("t,accel\n")
        fh.writelines(f"{a:.9f},{float(b)!r}\n" for a, b in zip(t, x))
    io.savemat(tmp_path / "r.mat", {"X999_DE_time": (x / G)[:, None],
                                    "X999RPM": np.array([[1797]])})
    np.savez(tmp_path / "r.npz", DE=(x / G)[:, None])
    for name, kw in (("r.wav", {}), ("r.csv", {}), ("r.mat", {"rate": rate}),
                     ("r.npz", {"rate": rate})):
        rec = read_recording(tmp_path / name, **kw)
        assert rec.rate == pytest.approx(rate, rel=1e-6)
        assert np.allclose(rec.accel, x, rtol=1e-6, atol=1e-5), name
        report, _ = analyze_recording(rec, CWRU)
        assert report.diagnosis.fault == "outer race", (name, report.diagnosis.summary())
    # the .mat says its RPM: no --set speed_rpm needed
    assert main(["analyze", str(tmp_path / "r.mat"), "--rate", str(rate), "--set",
                 "bearing.n_balls=9", "--set", "bearing.ball_diameter=7.94e-3", "--set",
                 "bearing.pitch_diameter=39.04e-3"]) == 0
    assert "at 1797 rpm" in capsys.readouterr().out


@pytest.mark.parametrize("argv, culprit", [
    (["1797_IR_7_DE12.npz"], "--rate"),
    (["1797_IR_7_DE12.npz", "--rate", "12000"], "speed_rpm"),
    (["1797_IR_7_DE12.npz", "--rate", "12000", "--channel", "XX", "--set", "speed_rpm=1797"],
     "XX"),
    (["1797_IR_7_DE12.npz", "--rate", "-5", "--set", "speed_rpm=1797"], "--rate"),
])
def test_bad_recording_arguments(capsys, argv, culprit):
    """Exit 2 with the missing or wrong piece named, no traceback."""
    assert main(["analyze", str(CWRU_DIR / argv[0]), *argv[1:]]) == 2
    err = capsys.readouterr().err
    assert culprit in err and "Traceback" not in err
