"""`bearing-sim run` (what `make run` does): node + recorder, then a summary."""

from bearing_sim_ros.cli import main


def test_run_records_and_summarizes(tmp_path, capsys):
    out = tmp_path / "first_run"
    assert main(["run", "--duration", "2", "--out", str(out), "--set", "daq_rate=25600"]) == 0
    text = capsys.readouterr().out
    assert "DAQ 25600 Hz" in text and " 0 gaps" in text and "x BPFO" in text
    assert (out / "metadata.yaml").is_file()


def test_run_rejects_bad_parameters_before_starting(tmp_path, capsys):
    assert main(["run", "--duration", "1", "--out", str(tmp_path / "x"),
                 "--set", "radial_load=-3"]) == 2
    assert "radial_load" in capsys.readouterr().err
    assert not (tmp_path / "x").exists()
