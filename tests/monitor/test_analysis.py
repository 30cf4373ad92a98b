"""The reference consumer's analysis on simulated bags."""

import numpy as np
import pytest

from bearing_sim_ros.bag.writer import BagWriter
from bearing_sim_ros.cli import main
from bearing_sim_ros.monitor.analysis import BlockAnalyzer, find_impulses
from bearing_sim_ros.offline.analyze import analyze_bag
from bearing_sim_ros.offline.record import ACCEL, topics

PAPER = ["--set", "contact.calibration=paper"]


def record(tmp_path, name, *sets, duration=1.6):
    out = tmp_path / name
    args = ["record", "--duration", str(duration), "--out", str(out), *PAPER]
    for s in sets:
        args += ["--set", s]
    assert main(args) == 0
    return out


@pytest.mark.parametrize("rpm", [1000.0, 1500.0, 2000.0])
def test_bpfo_found_within_one_bin(tmp_path, rpm):
    bag = record(tmp_path, f"d{int(rpm)}", f"speed_rpm={rpm}")
    report, analyzer, _ = analyze_bag(bag)
    bin_hz = analyzer.rate / report.window_samples
    assert abs(report.values["dominant_hz"] - analyzer.bpfo) <= bin_hz


def test_defect_and_healthy_told_apart_by_attribution(tmp_path):
    # Figs. 22-23: healthy and a 0.5 mm defect have BPFO spectral peaks of the same order...
    healthy, _, _ = analyze_bag(record(tmp_path, "h", "defect.enabled=false"))
    small, _, _ = analyze_bag(record(tmp_path, "s", "defect.length=0.0005"))
    for k in range(1, 5):
        ratio = small.values[f"bpfo_{k}x"] / healthy.values[f"bpfo_{k}x"]
        assert 0.5 < ratio < 2.0
    # ...but the impulses are not of the same origin
    assert healthy.values["impulses_defect"] == 0 and healthy.values["impulses_load_zone"] > 50
    assert small.values["impulses_defect"] > 50
    assert healthy.level == 0 and small.level == 2


def test_dropped_block_is_reported(tmp_path, capsys):
    src = record(tmp_path, "full", "daq_rate=12000", duration=0.5)
    from mcap.reader import make_reader
    dst = tmp_path / "dropped"
    with BagWriter(dst) as w, open(src / "full_0.mcap", "rb") as fh:
        for t in topics(200):
            w.add_topic(t)
        n_accel = 0
        for _, ch, msg in make_reader(fh).iter_messages():
            if ch.topic == ACCEL:
                n_accel += 1
                if n_accel == 10:
                    continue  # lost on the way
            w.write(ch.topic, msg.data, msg.log_time, msg.publish_time)
    report, analyzer, _ = analyze_bag(dst, window=5.0)
    assert len(analyzer.gaps) == 1 and analyzer.gaps[0].missing == 240  # one 20 ms block
    assert report.level >= 1 and "gap" in " ".join(report.reasons)
    assert main(["analyze", str(dst)]) == 0
    assert "240 samples missing" in capsys.readouterr().out


def test_window_restarts_after_a_gap():
    a = BlockAnalyzer(1000.0, 10.0, window=2.0)
    a.add_block(0, np.ones(500))
    a.add_block(600_000_000, np.ones(500))  # 100 samples missing
    assert a.gaps[0].missing == 100 and a.samples()[0].size == 500


def test_impulse_onsets():
    rate = 10000.0
    x = np.random.default_rng(0).standard_normal(20000) * 0.01
    for i in (3000, 9000, 15000):
        x[i:i + 50] += 5 * np.exp(-np.arange(50) / 10.0)
    np.testing.assert_allclose(find_impulses(x, rate, refractory=0.1), [3000, 9000, 15000],
                               atol=4)


def test_analyze_rejects_a_non_bag(tmp_path, capsys):
    assert main(["analyze", str(tmp_path)]) == 2
    assert "not a bag" in capsys.readouterr().err
