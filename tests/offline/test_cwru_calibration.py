"""The calibrated CWRU scenarios against the rig's four records (issue 14, items 3-4;
docs/validation.md "A real machine"): config/cwru_6205_*.yaml share one parameter set and
differ in their fault only; simulated as long as each record at its rate, every figure is
within the calibration's tolerance (rms x2, kurtosis and crest +-50 %, energy median above
1 kHz +-15 %, envelope lines over the floor at the fault frequency, 1X and FTF x3) except
the gaps docs/validation.md names, which are asserted to remain outside (so that the
document stays true: a model that reaches one must update both)."""

from pathlib import Path

import pytest

from bearing_sim_ros.config.files import read_parameter_file
from bearing_sim_ros.config.scenario import scenario_from_flat
from bearing_sim_ros.offline.cwru import (
    CASES,
    FIGURES,
    RECORDS,
    Comparison,
    compare_case,
    impulsiveness,
    scenario_parameters,
    shared_parameters,
    simulate,
)
from bearing_sim_ros.offline.recordings import ExternalRecording, analyze_recording

ROOT = Path(__file__).resolve().parents[2]
CWRU_DIR = ROOT.parent / "shared" / "data" / "cwru"
CONFIG = ROOT / "config"
#: the figures the calibration does not reach (docs/validation.md, "What does not match")
GAPS: dict[str, set[str]] = {}
#: each scenario's fault: the enabled fault groups
FAULTS = {"normal": set(), "outer race @6": {"defect"}, "inner race": {"inner_defect"},
          "ball": {"ball_defect"}}


def test_the_four_scenarios_share_everything_but_their_fault():
    shared = shared_parameters(CONFIG)  # raises if one file differs outside its fault
    assert shared["speed_rpm"] == 1797.0 and shared["bearing.n_balls"] == 9
    for case in CASES:
        flat = read_parameter_file(CONFIG / case.config)
        on = {g for g in ("defect", "inner_defect", "ball_defect") if flat.get(f"{g}.enabled")}
        assert on == FAULTS[case.name], case.config
        for g in on:  # the records' 0.007 in EDM faults, 0.011 in deep
            assert flat[f"{g}.length"] == pytest.approx(0.1778e-3)
            assert flat[f"{g}.depth"] == pytest.approx(0.2794e-3)
        assert flat["daq_rate"] == case.rate


@pytest.mark.parametrize("case", CASES, ids=lambda c: c.name)
def test_each_record_within_the_calibration_tolerances(case):
    assert CWRU_DIR.is_dir(), f"{CWRU_DIR} is missing: the CWRU records belong beside the repo"
    c = compare_case(case, CWRU_DIR, CONFIG)
    gaps = GAPS.get(case.name, set())
    outside = {label for (label, _), ok in zip(FIGURES, c.within) if not ok}
    report = {label: round(e, 2) for (label, _), e in zip(FIGURES, c.errors)}
    assert outside == gaps, (case.name, report)


#: what the monitor names each simulated scenario; the ball: None, no strong claim, as on
#: its real record (tests/offline/test_recordings.py): the wandering axis strikes rarely and
#: the rough rolling is noise (docs/validation.md)
NAMED = {"normal": "healthy", "outer race @6": "outer race", "inner race": "inner race",
         "ball": None}


@pytest.mark.parametrize("case", CASES, ids=lambda c: c.name)
def test_the_monitor_names_each_calibrated_scenario(case):
    flat = {**scenario_parameters(case, CONFIG), "daq_rate": case.rate}
    x = simulate(flat, 5.0)
    rec = ExternalRecording(CONFIG / case.config, x, case.rate, "sim", None)
    report, _ = analyze_recording(rec, scenario_from_flat(flat).model)
    d = report.diagnosis
    if NAMED[case.name] is None:
        assert not d.strong, d.summary()
        lines = [ln.name for ln in d.evidence["rolling element"]]
        assert lines == ["2 BSF", "2 BSF - FTF", "2 BSF + FTF", "FTF", "BSF"]
    else:
        assert d.fault == NAMED[case.name], d.summary()
        assert d.strong or d.fault == "healthy", d.summary()


def test_a_process_pool_gives_the_same_figures_in_the_same_order():
    """benchmarks/cwru_identify.py and cwru_compare.py simulate the cases in processes: the
    figures are those of the sequential run, case by case (every case is seeded); another
    seed set changes them."""
    from bearing_sim_ros.offline.cwru import compare, process_pool, seed_set

    alone = compare(CWRU_DIR, CONFIG, None, 0.5)
    with process_pool(2) as pool:
        pooled = compare(CWRU_DIR, CONFIG, None, 0.5, pool)
        other = compare(CWRU_DIR, CONFIG, seed_set(1), 0.5, pool)
    assert [c.case for c in pooled] == list(CASES)
    assert [c.errors for c in pooled] == [c.errors for c in alone]
    assert [c.errors for c in other] != [c.errors for c in alone]


def test_impulsiveness_is_the_rank_correlation_of_kurtosis_with_the_1x_line():
    """offline.cwru.impulsiveness on known answers: Spearman's rho of the kurtosis with the
    envelope's 1X line over the faulty records (the healthy one left out), of the side
    asked for, of the kinds asked for; NaN below three records."""
    from bearing_sim_ros.monitor.signature import Signature

    def sig(kurtosis, env_1x):
        return Signature(1.0, kurtosis, 5.0, (1e3, 2e3, 3e3), 10.0, env_1x, 5.0, (1e3, 4e3))

    faulty = [c for c in RECORDS if c.kind != "healthy"][:5]
    normal = next(c for c in RECORDS if c.kind == "healthy")
    ranks = [(3.0, 11.0), (4.2, 18.0), (7.6, 49.0), (21.0, 174.0), (35.0, 253.0)]
    res = [Comparison(c, sig(k, x), sig(k, 300.0 - x)) for c, (k, x) in zip(faulty, ranks)]
    res.append(Comparison(normal, sig(100.0, 1.0), sig(100.0, 1.0)))  # would break the order
    assert impulsiveness(res) == (pytest.approx(1.0), 5)
    assert impulsiveness(res, "sim") == (pytest.approx(-1.0), 5)
    kinds = {c.kind for c in faulty}
    assert impulsiveness(res, kinds=iter(kinds))[1] == 5  # an iterator of kinds too
    others = {c.kind for c in RECORDS} - kinds - {"healthy"}
    assert impulsiveness(res, kinds=others)[1] == 0
    swapped = res[:3] + [Comparison(faulty[3], sig(35.0, 174.0), sig(1, 1)),
                         Comparison(faulty[4], sig(21.0, 253.0), sig(1, 1))]
    assert impulsiveness(swapped)[0] == pytest.approx(0.9)  # one swap of five: 1 - 6 * 2 / 120
    rho, n = impulsiveness(res[:2])
    assert n == 2 and rho != rho


def test_identify_refuses_a_name_it_does_not_search():
    """benchmarks/cwru_identify.py --only with a name outside its search space: exit 2
    naming it and the names it searches, no traceback (it was left out without a word)."""
    import subprocess
    import sys

    script = ROOT / "benchmarks" / "cwru_identify.py"
    out = subprocess.run([sys.executable, str(script), "--only",
                          "radial_load,transmission.band_noise_hz", "--budget", "1"],
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 2, out.stderr
    assert "--only transmission.band_noise_hz: not a searched parameter" in out.stderr
    assert "radial_load" in out.stderr and "Traceback" not in out.stderr
