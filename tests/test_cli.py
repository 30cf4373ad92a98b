"""`bearing-sim simulate`: the npz contents, parameter files, --set and bad input."""

import json
import textwrap

import numpy as np
import pytest

from bearing_sim_ros.cli import main


def test_simulate_writes_documented_npz(tmp_path, capsys):
    out = tmp_path / "run.npz"
    assert main(["simulate", "--duration", "0.02", "--out", str(out),
                 "--set", "radial_load=500", "--set", "defect.angle_deg=1.9"]) == 0
    with np.load(out) as z:
        for key in ("t", "housing_accel", "shaft_accel", "n_lz", "cage_angle", "impact_t",
                    "impact_ball", "impact_force", "params"):
            assert key in z.files
        assert z["t"].shape == z["housing_accel"].shape == (40000,)
        params = json.loads(str(z["params"]))
    assert params["radial_load"] == 500.0 and params["defect.angle_deg"] == 1.9
    assert "wrote" in capsys.readouterr().out


def test_params_file_and_override(tmp_path):
    f = tmp_path / "p.yaml"
    f.write_text(textwrap.dedent("""\
        bearing_sim:
          ros__parameters:
            speed_rpm: 1000
            defect:
              enabled: false
              length: 1e-3
        """))
    out = tmp_path / "a.npz"
    assert main(["simulate", "--params", str(f), "--set", "speed_rpm=1200",
                 "--duration", "0.005", "--out", str(out)]) == 0
    with np.load(out) as z:
        p = json.loads(str(z["params"]))
        assert len(z["impact_t"]) == 0
    assert p["speed_rpm"] == 1200.0 and p["defect.enabled"] is False


@pytest.mark.parametrize("argv,message", [
    (["--set", "radial_load=-5"], "radial_load"),
    (["--set", "nonsense=1"], "unknown parameter 'nonsense'"),
    (["--set", "defect.depth=1e-5"], "critical depth"),
    (["--set", "radial_load"], "name=value"),
    (["--params", "/nonexistent.yaml"], "cannot read parameter file"),
])
def test_bad_arguments_exit_nonzero(tmp_path, capsys, argv, message):
    code = main(["simulate", "--duration", "0.001", "--out", str(tmp_path / "x.npz"), *argv])
    assert code != 0
    assert message in capsys.readouterr().err


def test_refuses_to_overwrite(tmp_path, capsys):
    out = tmp_path / "x.npz"
    out.write_bytes(b"keep")
    assert main(["simulate", "--duration", "0.001", "--out", str(out)]) != 0
    assert out.read_bytes() == b"keep"
    assert "exists" in capsys.readouterr().err


def test_wrong_section_in_params_file(tmp_path, capsys):
    f = tmp_path / "p.yaml"
    f.write_text("other_node:\n  ros__parameters: {speed_rpm: 1}\n")
    assert main(["simulate", "--params", str(f), "--duration", "0.001",
                 "--out", str(tmp_path / "x.npz")]) != 0
    assert "no section for node 'bearing_sim'" in capsys.readouterr().err


def test_record_writes_a_bag_and_refuses_overwrite(tmp_path, capsys):
    out = tmp_path / "bag"
    assert main(["record", "--duration", "0.1", "--out", str(out), "--set", "daq_rate=12000",
                 "--compression", "lz4"]) == 0
    assert (out / "metadata.yaml").is_file() and (out / "bag_0.mcap").is_file()
    assert "recorded 0.1 s at 12000 Hz" in capsys.readouterr().out
    assert main(["record", "--duration", "0.1", "--out", str(out)]) == 2
    assert "never overwritten" in capsys.readouterr().err


@pytest.mark.parametrize("argv,message", [
    (["--split-size", "0.1"], "split size"),
    (["--chunk-size", "0.5"], "--chunk-size"),
    (["--set", "daq_rate=10"], "daq_rate"),
    (["--duration", "-1"], "--duration"),
])
def test_record_bad_options(tmp_path, capsys, argv, message):
    args = ["record", "--duration", "0.1", "--out", str(tmp_path / "b"), *argv]
    assert main(args) == 2
    assert message in capsys.readouterr().err


def test_bag_reindex_cli(tmp_path, capsys):
    out = tmp_path / "r"
    assert main(["record", "--duration", "0.05", "--out", str(out)]) == 0
    (out / "metadata.yaml").unlink()
    assert main(["bag", "reindex", str(out)]) == 0
    assert (out / "metadata.yaml").is_file()
    assert "/bearing_sim/accel" in capsys.readouterr().out
    assert main(["bag", "reindex", str(tmp_path)]) == 2


class _Tty:
    """A stderr that says it is a terminal."""

    def __init__(self):
        import io
        self.buf = io.StringIO()

    def isatty(self):
        return True

    def write(self, s):
        return self.buf.write(s)

    def flush(self):
        pass


@pytest.mark.parametrize("quiet", [False, True])
def test_progress_bar_on_a_terminal_only(tmp_path, monkeypatch, capsys, quiet):
    import sys

    tty = _Tty()
    monkeypatch.setattr(sys, "stderr", tty)
    argv = ["record", "--duration", "0.3", "--out", str(tmp_path / "b")] + (
        ["--quiet"] if quiet else [])
    assert main(argv) == 0
    assert ("recording" in tty.buf.getvalue()) is not quiet
    monkeypatch.undo()
    # piped (not a terminal): no bar whatever the option
    assert main(["analyze", str(tmp_path / "b")]) == 0
    assert "reading" not in capsys.readouterr().err


def test_params_lists_every_parameter_of_a_scenario(capsys):
    """`bearing-sim params` names every parameter the node declares (the model's, the DAQ's,
    the node's: config/scenario.all_entries), each once, with its default."""
    from bearing_sim_ros.config.scenario import all_entries

    assert main(["params"]) == 0
    lines = capsys.readouterr().out.splitlines()
    names = [ln.split()[0] for ln in lines if ln and not ln[0].isspace() and ln[0] != "#"]
    assert names == [e.name for _, e in all_entries()]
    row = next(ln for ln in lines if ln.startswith("sensor.noise_density "))
    assert "0.00025" in row and "(m/s^2)/sqrt(Hz)" in row
    row = next(ln for ln in lines if ln.startswith("transmission.mode_reading "))
    assert "absolute" in row and "'relative'" in row
