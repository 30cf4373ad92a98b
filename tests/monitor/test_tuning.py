"""The monitor's fault-type rules (monitor/diagnosis.Rules) as the monitor's parameters, and
the procedure that sets them from simulated windows (monitor/tuning.py, issue 26 item 5)."""

from pathlib import Path

import numpy as np
import pytest

from bearing_sim_ros import specs
from bearing_sim_ros.config.settings import MonitorSettings
from bearing_sim_ros.monitor.analysis import BlockAnalyzer
from bearing_sim_ros.monitor.configure import rules_from
from bearing_sim_ros.monitor.diagnosis import DEFAULT_RULES, Rules
from bearing_sim_ros.monitor.tuning import (
    Evidence,
    choose_rules,
    decide,
    evidence,
    round_up,
)
from bearing_sim_ros.offline.cwru import simulate

ROOT = Path(__file__).resolve().parents[2]


def test_the_default_settings_are_the_constants_rules():
    """MonitorSettings' rule fields default to monitor/diagnosis.py's constants, so a monitor
    without a rules file decides as before."""
    assert rules_from(MonitorSettings()) == DEFAULT_RULES
    r = rules_from(MonitorSettings(line_outer=7.0, strong_ball=5.6))
    assert r.line_of("outer race") == 7.0 and r.strong_of("rolling element") == 5.6
    with pytest.raises(Exception, match="line_outer"):
        specs.from_flat({"line_outer": 0.5}, MonitorSettings)


@pytest.fixture(scope="module")
def windows():
    """Half-second windows of the CWRU scenarios at 12 kHz: healthy, outer race (6:00 and
    12:00 at 0.021 in), inner race (the calibrated files)."""
    cases = {"healthy": ("cwru_6205_normal.yaml", {}),
             "outer race": ("cwru_6205_outer_race.yaml", {}),
             "outer race 12:00": ("cwru_6205_outer_race.yaml",
                                  {"defect.angle_deg": 180.0, "defect.length": 5.334e-4}),
             "inner race": ("cwru_6205_inner_race.yaml", {})}
    from bearing_sim_ros.config.files import read_parameter_file
    from bearing_sim_ros.offline.cwru import frequencies

    out = {}
    for name, (f, over) in cases.items():
        flat = {**read_parameter_file(ROOT / "config" / f), **over, "daq_rate": 12000.0}
        fr = frequencies(flat)[1]
        out[name] = (simulate(flat, 2.0), fr)
    return out


def test_decide_is_the_diagnosis_of_every_window(windows):
    """tuning.decide on the evidence table gives, for any rules, the fault type that
    BlockAnalyzer (monitor/diagnosis.diagnose) names with those rules, window by window, and
    its first-line ratio as the score."""
    rule_sets = [(100.0, 6.0, 6.0), (7.0, 8.0, 4.0), (3.0, 3.0, 2.5), (40.0, 2.5, 60.0)]
    checked = 0
    for x, fr in windows.values():
        ev = evidence(x, 12000.0, fr, 0.5)
        assert ev.first.shape == (4, 3)
        for lines in rule_sets:
            code, score = decide(ev, lines)
            rules = Rules(*lines, DEFAULT_RULES.confirm, 30.0, 30.0, 30.0)
            for k in range(4):
                an = BlockAnalyzer(12000.0, fr.bpfo, window=0.5, frequencies=fr, rules=rules)
                an.attributable = False
                an.add_block(0, x[k * 6000:(k + 1) * 6000])
                d = an.report().diagnosis
                assert code[k] == d.code, (lines, k, d.summary())
                assert score[k] == pytest.approx(d.score, rel=1e-12)
                checked += 1
    assert checked == 64


def test_choose_rules_by_balanced_accuracy_with_few_false_alarms():
    """On a made-up evidence table: healthy windows with every line at 2-4x, outer-race ones
    with BPFO at 10-40x (and a BPFI up to 5x), inner-race ones with BPFI 9-30x and BPFO up
    to 8x: the procedure names the outer race from above the healthy and at most the outer
    race's smallest, the inner race likewise, all of them right, and a call is strong only
    above every wrong call's ratio. With a grid whose every rule set names faults in
    healthy windows, it refuses."""
    rng = np.random.default_rng(0)
    n = 60
    h = rng.uniform(2.0, 4.0, (n, 3))
    o = np.column_stack([rng.uniform(10.0, 40.0, n), rng.uniform(1.0, 5.0, n),
                         rng.uniform(1.0, 3.0, n)])
    i = np.column_stack([rng.uniform(1.0, 8.0, n), rng.uniform(9.0, 30.0, n),
                         rng.uniform(1.0, 3.0, n)])
    first = np.vstack([h, o, i])
    ev = Evidence(first, np.full_like(first, 5.0), np.full_like(first, 0.5), np.ones(3 * n))
    truth = np.repeat([0, 1, 2], n)
    rules, score = choose_rules(ev, truth)
    assert 4.0 < rules.line_of("outer race") <= first[truth == 1, 0].min()
    assert 4.0 < rules.line_of("inner race") <= first[truth == 2, 1].min()
    assert score["per_class"]["healthy"] >= 0.95
    assert score["per_class"]["outer race"] == 1.0 and score["per_class"]["inner race"] == 1.0
    code, top = decide(ev, rules.lines)
    for k, fault in enumerate(("outer race", "inner race", "rolling element")):
        wrong = top[(code == k + 1) & (truth != k + 1)]
        assert np.all(wrong < rules.strong_of(fault))
        assert rules.strong_of(fault) >= rules.line_of(fault)
    assert score["per_class"]["healthy"] == 1.0 and score["balanced_accuracy"] == 1.0
    with pytest.raises(ValueError, match="healthy"):
        choose_rules(Evidence(first, np.full_like(first, 5.0), np.full_like(first, 0.5),
                              np.ones(3 * n)), np.repeat([0, 1, 2], n), grid=(2.5,))


def test_round_up_keeps_two_digits():
    assert [round_up(v) for v in (8.327, 26.3, 5.55, 99.7, 0.0123)] == [
        8.4, 27.0, 5.6, 100.0, 0.013]


def test_the_rig_rules_file_is_the_monitors_parameters_and_analyze_reads_it(tmp_path, capsys):
    """config/monitor/cwru_6205.yaml (benchmarks/monitor_rules.py --write) is a bearing_monitor
    parameter file: `bearing-sim analyze --monitor` decides with its rules, the same the
    monitor node is given (its settings); a bad value in such a file is refused (exit 2)."""
    from bearing_sim_ros.cli import main
    from bearing_sim_ros.config.settings import monitor_settings_of

    path = ROOT / "config" / "monitor" / "cwru_6205.yaml"
    s = monitor_settings_of("--monitor", [str(path)])
    assert s.window == 1.0 and s.line_outer < 100.0
    bad = tmp_path / "bad.yaml"
    bad.write_text("bearing_monitor:\n  ros__parameters:\n    line_outer: 0.1\n")
    rec = ROOT.parent / "shared" / "data" / "cwru" / "1797_OR@3_7_DE12.npz"
    assert rec.exists()
    assert main(["analyze", str(rec), "--rate", "12000", "--params",
                 str(ROOT / "config" / "cwru_6205_normal.yaml"), "--monitor", str(bad),
                 "--quiet"]) == 2
    assert "line_outer" in capsys.readouterr().err
    for monitor, named in (([], "HEALTHY"), (["--monitor", str(path)], "OUTER RACE")):
        assert main(["analyze", str(rec), "--rate", "12000", "--window", "1", "--params",
                     str(ROOT / "config" / "cwru_6205_normal.yaml"), *monitor,
                     "--quiet"]) == 0
        assert f"fault type: {named}" in capsys.readouterr().out


def test_the_live_monitor_takes_the_same_rules(tmp_path):
    """NodeSettings.monitor_params: the Foxglove server's live monitor (monitor/live_view
    SpectrumView, built by ros/live.StreamViews with these settings) decides with the rules
    file's rules, as the monitor node and analyze do; a file the monitor would refuse is
    refused as the node's parameter, naming it."""
    from bearing_sim_ros.config.settings import NodeSettings, monitor_settings_of
    from bearing_sim_ros.errors import ParameterError
    from bearing_sim_ros.monitor.configure import analyzer_for
    from bearing_sim_ros.monitor.live_view import SpectrumView

    path = str(ROOT / "config" / "monitor" / "cwru_6205.yaml")
    assert NodeSettings(monitor_params=path).monitor_params == path
    settings = monitor_settings_of("monitor_params", [path])
    info = {"sample_rate_hz": 12000.0, "segment_origin_ns": 0,
            "parameters": {"speed_rpm": 1797.0}}
    view = SpectrumView(info, 0.5, settings=settings)
    assert view.analyzer.rules == rules_from(settings) != DEFAULT_RULES
    assert analyzer_for(info, settings).rules == view.analyzer.rules
    bad = tmp_path / "bad.yaml"
    bad.write_text("bearing_monitor:\n  ros__parameters:\n    strong_ball: 0.0\n")
    with pytest.raises(ParameterError, match="monitor_params.*strong_ball"):
        NodeSettings(monitor_params=str(bad))
