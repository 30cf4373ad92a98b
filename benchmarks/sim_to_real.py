"""Sim-to-real: a classifier trained on the simulated rig only, tested on the real one
(issue 26, item 4).

    .venv/bin/python benchmarks/sim_to_real.py [--spec config/datasets/cwru_sim_to_real.yaml]
        [--out datasets/sim_to_real] [--workers 2] [--window 4096] [--data ../shared/data/cwru]
        [--high-pass HZ] [--draws N] [--set NAME=VALUE ...] [--without NAMES]

1. builds the labelled dataset of the calibrated CWRU rig with `bearing-sim dataset` (the
   spec: fault type x size x location x speed, repeats with their own seeds; a dataset
   already there is resumed, not redone);
2. cuts every run and every real record into windows of ``--window`` samples at 12 kHz
   (the 48 kHz normal baseline decimated by 4 with a zero-phase FIR filter first) and
   computes the standard feature set of monitor/features.py on each;
3. trains a scikit-learn random forest (500 trees, balanced class weights, seed 0) on the
   simulated windows only: first on every repeat but the last and scores the last (the
   simulator against itself), then on all of them;
4. classifies every window of the real records in ``--data``: window accuracy, each
   record's vote (the majority of its windows) and the confusion matrix, printed; and the
   window accuracy without the record that item 1 shows to be unlike every other (UNLIKE:
   OR@6_14, docs/validation.md "Fault size and location"), the exception the issue's goal
   makes for the votes, beside the figure over all;
5. (one dataset) where each real record lies outside the simulated windows of its own
   class: the features whose median over the record's windows is outside the 2.5-97.5
   percentiles of its class's simulated windows, the forest's most important first (what
   the simulation does not cover, feature by feature).

``--set NAME=VALUE`` (repeatable): a value of the machine block over the spec's, in every
run (a block tried without writing it into the four CWRU files; the spec with it is written
beside the dataset, or into each draw's directory).

``--without NAMES``: the classifier without those features (comma-separated names of
monitor/features.FEATURES), e.g. ``log_rms``, the one feature that depends on the sensor's
calibration (a pipeline meant to run on sensors of unknown gain leaves it out).

``--draws N``: the same for N datasets, the spec's seed and the N - 1 after it (each in
``--out``/draw_SEED, resumed if there), one line each and their mean, least and most, then
each record's windows right in each draw and in how many draws its vote is right: the
benchmark's figure is one draw of the simulated rig, and a forest's vote on a record the
simulation does not cover moves with it.

scikit-learn is a benchmark dependency (the extra 'benchmark', pinned in requirements.txt),
not one of the package's. docs/validation.md records a run.
"""

from __future__ import annotations

import argparse
import os
import platform
import subprocess
import sys
import time
from collections import Counter
from pathlib import Path

import numpy as np
import yaml

from bearing_sim_ros.monitor.diagnosis import FAULT_TYPES
from bearing_sim_ros.monitor.features import FEATURES, HIGH_PASS_HZ
from bearing_sim_ros.offline.cwru import RECORDS as CWRU_RECORDS
from bearing_sim_ros.physics.faults import REGISTRY

ROOT = Path(__file__).resolve().parents[1]
#: the classes, in the monitor's order of fault codes
CLASSES = FAULT_TYPES
#: dataset labels (manifest fault_type: the fault registry's names) -> class
LABEL = {"healthy": "healthy", **{name: cls.label for name, cls in REGISTRY.items()}}
#: the real records: file -> class (offline/cwru.RECORDS; ../shared/data/cwru/README.md)
RECORDS = {case.record: case.kind for case in CWRU_RECORDS}
RATE = 12000.0
#: the records item 1 shows to be unlike every other (docs/validation.md, "Fault size and
#: location": OR@6_14's rms, kurtosis and BPFO line against the other outer races')
UNLIKE = ("1797_OR@6_14_DE12.npz",)


def build_dataset(spec: Path, out: Path, workers: int) -> None:
    """`bearing-sim dataset` of ``spec`` into ``out``; its failure (a bad value of the spec
    or of --set, its message on stderr) ends the benchmark with its exit status."""
    cmd = [sys.executable, "-m", "bearing_sim_ros.cli", "dataset", str(spec), "--out",
           str(out), "--workers", str(workers)]
    print("$ " + " ".join(cmd[2:]), flush=True)
    t0 = time.monotonic()
    done = subprocess.run(cmd, cwd=ROOT)
    if done.returncode != 0:
        raise SystemExit(done.returncode)
    print(f"  dataset ready in {time.monotonic() - t0:.0f} s", flush=True)


def simulated(out: Path, window: int, high_pass: float = HIGH_PASS_HZ):
    """(features, class, repeat, run id) of every window of every run."""
    from bearing_sim_ros.monitor.features import feature_vector, windows
    from bearing_sim_ros.offline.cwru import frequencies
    from bearing_sim_ros.offline.dataset.reader import open_dataset

    X, y, rep, run = [], [], [], []
    for r in open_dataset(out).runs():
        fr = frequencies(r.parameters)[1]
        for w in windows(np.asarray(r.samples["housing_accel"], np.float64), window):
            X.append(feature_vector(w, r.sample_rate_hz, fr, high_pass))
            y.append(LABEL[r.labels["fault_type"]])
            rep.append(int(r.labels["repeat"]))
            run.append(r.run_id)
    return np.array(X), np.array(y), np.array(rep), run


def real_records(data: Path):
    """(record, class, housing acceleration in m/s^2 at RATE) of each real record there (the
    48 kHz baseline decimated by 4 with a zero-phase FIR filter first)."""
    from scipy.signal import decimate

    from bearing_sim_ros.offline.recordings import read_recording

    for name, cls in RECORDS.items():
        path = data / name
        if not path.exists():
            print(f"  {name}: missing, skipped")
            continue
        normal = "Normal" in name  # the baseline is at 48 kHz, the fault records at 12 kHz
        x = read_recording(path, rate=4 * RATE if normal else RATE).accel  # DE, g -> m/s^2
        yield name, cls, decimate(x, 4, ftype="fir", zero_phase=True) if normal else x


def rig_frequencies():
    """The monitor's fault frequencies of the CWRU rig (config/cwru_6205_normal.yaml)."""
    from bearing_sim_ros.config.scenario import load_scenario
    from bearing_sim_ros.offline.cwru import frequencies

    return frequencies(load_scenario([ROOT / "config" / "cwru_6205_normal.yaml"]
                                     ).model.to_flat())[1]


def real(data: Path, window: int, high_pass: float = HIGH_PASS_HZ):
    """{record: (features of its windows, class)} of the real records."""
    from bearing_sim_ros.monitor.features import feature_vector, windows

    fr = rig_frequencies()
    return {name: (np.array([feature_vector(w, RATE, fr, high_pass)
                             for w in windows(x, window)]), cls)
            for name, cls, x in real_records(data)}


def classifier():
    from sklearn.ensemble import RandomForestClassifier

    return RandomForestClassifier(n_estimators=500, class_weight="balanced", random_state=0,
                                  n_jobs=1)


def confusion(truth: list[str], pred: list[str]) -> str:
    head = "true \\ predicted".ljust(18) + "".join(c[:10].rjust(11) for c in CLASSES)
    rows = [head]
    for t in CLASSES:
        rows.append(t.ljust(18) + "".join(str(sum(1 for a, b in zip(truth, pred)
                                                  if a == t and b == p)).rjust(11)
                                          for p in CLASSES))
    return "\n".join(rows)


def evaluate(X, y, rep, records, quiet: bool = False) -> dict:
    """Train, score, classify: the figures (and print them unless ``quiet``)."""
    say = (lambda *a, **k: None) if quiet else print
    last = rep.max()
    clf = classifier().fit(X[rep < last], y[rep < last]) if last > 0 else None
    sim_acc = float(np.mean(clf.predict(X[rep == last]) == y[rep == last])) if clf else None
    if sim_acc is not None:
        say(f"simulated, trained on repeats < {last}, scored on repeat {last}: "
            f"{sim_acc * 100:.1f} % of {int(np.sum(rep == last))} windows")
    clf = classifier().fit(X, y)
    truth, pred, votes = [], [], {}
    say(f"\nreal records (trained on all {len(y)} simulated windows):")
    for name, (F, cls) in records.items():
        p = clf.predict(F)
        truth += [cls] * len(p)
        pred += list(p)
        count = Counter(p)
        vote = count.most_common(1)[0][0]
        votes[name] = (cls, vote, count[cls] / len(p))
        say(f"  {name:<24} {cls:<16} vote {vote:<16} {count[cls]:3d}/{len(p)} windows right"
            + ("" if vote == cls else "   <- WRONG") + "   "
            + ", ".join(f"{k} {v}" for k, v in count.most_common()))
    hit = np.array(truth) == np.array(pred)
    acc = float(np.mean(hit))
    counted = np.concatenate([np.full(len(records[name][0]), name not in UNLIKE)
                              for name in records])
    acc_like = float(np.mean(hit[counted])) if counted.any() else acc
    right = sum(1 for c, v, _ in votes.values() if c == v)
    say(f"\nwindow accuracy on the real records: {acc * 100:.1f} % of {len(truth)}; "
        f"records voted right: {right} of {len(votes)}")
    say(f"without {', '.join(UNLIKE)} (unlike every other record): {acc_like * 100:.1f} % of "
        f"{int(counted.sum())} windows")
    say(confusion(truth, pred))
    return {"sim_accuracy": sim_acc, "real_accuracy": acc, "real_accuracy_like": acc_like,
            "votes": votes,
            "importances": dict(zip(range(X.shape[1]), clf.feature_importances_))}


#: the central share of a class's simulated windows a real record's feature is read
#: against in :func:`gaps`
GAP_RANGE = (2.5, 97.5)


def gaps(X, y, records, names) -> dict[str, list[tuple[str, float, float, float, float]]]:
    """Where each real record falls outside the simulation of its own class: for every
    feature (``names``, the columns of X), the median over the record's windows against the
    GAP_RANGE percentiles of the simulated windows of its class (y). Returns {record:
    [(feature, the record's median, the simulated low and high, the share of simulated
    windows below the median)]} of the features outside, in the columns' order."""
    lo_q, hi_q = GAP_RANGE
    out = {}
    for name, (F, cls) in records.items():
        sim = X[y == cls]
        rows = []
        if len(sim):
            med = np.median(F, axis=0)
            lo, hi = np.percentile(sim, [lo_q, hi_q], axis=0)
            for j, feature in enumerate(names):
                if med[j] < lo[j] or med[j] > hi[j]:
                    rows.append((feature, float(med[j]), float(lo[j]), float(hi[j]),
                                 float(np.mean(sim[:, j] < med[j]))))
        out[name] = rows
    return out


def print_gaps(found: dict, importances: dict, names) -> None:
    """:func:`gaps` per record, the forest's most important features first."""
    rank = {names[i]: -v for i, v in importances.items()}
    lo_q, hi_q = GAP_RANGE
    print(f"\nwhere each record lies outside its class's simulated windows ({lo_q:g}-{hi_q:g} "
          "percentiles; the record's median window, the forest's most important first):")
    for name, rows in found.items():
        rows = sorted(rows, key=lambda r: rank.get(r[0], 0.0))
        text = "; ".join(f"{f} {m:.3g} ({a:.3g}..{b:.3g})" for f, m, a, b, _ in rows[:6])
        more = f"; {len(rows) - 6} more" if len(rows) > 6 else ""
        print(f"  {name:<24} {len(rows):2d} of {len(names)}" + (f": {text}{more}" if rows
                                                                else ""))


def kept(names, drop) -> np.ndarray:
    """Which of ``names`` (monitor/features.FEATURES) stay when ``drop`` is left out; an
    unknown name, or all of them: ValueError."""
    unknown = sorted(set(drop) - set(names))
    if unknown:
        raise ValueError(f"--without {','.join(unknown)}: not a feature (one of "
                         f"{', '.join(names)})")
    keep = np.array([n not in drop for n in names])
    if not keep.any():
        raise ValueError("--without: every feature left out, the classifier would see none")
    return keep


def without(X, records, names, drop) -> tuple:
    """(X, records, names) without the features ``drop`` (:func:`kept`): a classifier that
    does not see them, e.g. ``log_rms``, the one feature that depends on the sensor's
    calibration."""
    keep = kept(names, drop)
    return (X[:, keep], {k: (F[:, keep], c) for k, (F, c) in records.items()},
            tuple(n for n, k in zip(names, keep) if k))


def draw_spec(spec: Path, seed: int | None, out: Path, sets: dict | None = None) -> Path:
    """The spec with ``seed`` (None: its own), the values of ``sets`` over its ``set`` (a
    machine block given on the command line: the same in every run, like the files' shared
    block under it) and its base (if it names one) made absolute, written to
    ``out``/spec.yaml."""
    doc = yaml.safe_load(spec.read_text())
    if seed is not None:
        doc["seed"] = int(seed)
    if sets:
        doc["set"] = {**(doc.get("set") or {}), **sets}
    if doc.get("base"):
        doc["base"] = str((spec.parent / doc["base"]).resolve())
    out.mkdir(parents=True, exist_ok=True)
    path = out / "spec.yaml"
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    return path


def add_set_option(p: argparse.ArgumentParser) -> None:
    p.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                   help="a value of the machine block over the spec's (repeatable): a block "
                        "tried without writing it into the four config/cwru_6205_*.yaml")


def parse_sets(p: argparse.ArgumentParser, texts: list[str]) -> dict:
    """``--set`` NAME=VALUE pairs as a mapping (a malformed one: the parser's exit 2)."""
    from bearing_sim_ros.config.files import parse_assignment
    from bearing_sim_ros.errors import BearingSimError

    try:
        return dict(parse_assignment(t) for t in texts)
    except BearingSimError as e:
        p.error(str(e))


def spec_of(a) -> Path:
    """The spec one dataset is built from: ``--spec`` itself, or with ``--set`` the spec
    with those values written beside the dataset (``--out``.spec/spec.yaml)."""
    if not a.sets:
        return Path(a.spec)
    out = Path(a.out).resolve()
    return draw_spec(Path(a.spec), None, out.parent / f"{out.name}.spec", a.sets)


def record_table(seeds: list[int], votes: list[dict], sizes: dict[str, int]) -> str:
    """Each real record over the draws: its windows right in each draw (``*``: the vote
    wrong) and in how many draws its vote is right. ``votes``: one evaluate()["votes"] per
    seed ({record: (class, vote, share of windows right)}); ``sizes``: each record's
    windows."""
    rows = ["record".ljust(26) + "true".ljust(17)
            + "".join(str(seed).rjust(8) for seed in seeds) + "   voted right"]
    for name, n in sizes.items():
        cells, right = [], 0
        for v in votes:
            cls, vote, share = v[name]
            right += vote == cls
            cells.append(f"{round(share * n)}/{n}{'' if vote == cls else '*'}".rjust(8))
        rows.append(f"{name:<26}{votes[0][name][0]:<17}" + "".join(cells)
                    + f"   {right} of {len(votes)}")
    return "\n".join(rows)


def draws(a, n: int) -> None:
    """The benchmark over ``n`` datasets, seeds the spec's and the n - 1 after it."""
    first = int(yaml.safe_load(Path(a.spec).read_text()).get("seed", 0))
    records = real(Path(a.data), a.window, a.high_pass)
    rows, votes = [], []
    for seed in range(first, first + n):
        out = Path(a.out).resolve() / f"draw_{seed}"
        build_dataset(draw_spec(Path(a.spec), seed, out, a.sets), out / "dataset", a.workers)
        X, y, rep, _ = simulated(out / "dataset", a.window, a.high_pass)
        X, records_used, _ = without(X, records, FEATURES, a.drop)
        res = evaluate(X, y, rep, records_used, quiet=True)
        votes.append(res["votes"])
        wrong = [name for name, (c, v, _) in res["votes"].items() if c != v]
        rows.append((res["real_accuracy"], res["real_accuracy_like"],
                     len(res["votes"]) - len(wrong)))
        print(f"seed {seed}: {res['real_accuracy'] * 100:.1f} % of the windows, "
              f"{res['real_accuracy_like'] * 100:.1f} % without {', '.join(UNLIKE)}; "
              f"{rows[-1][2]} of {len(res['votes'])} records voted right"
              + (f" (wrong: {', '.join(wrong)})" if wrong else ""), flush=True)
    acc, like, right = (np.array(c, dtype=np.float64) for c in zip(*rows))
    print(f"over {n} draws: {acc.mean() * 100:.1f} % of the windows ({acc.min() * 100:.1f}-"
          f"{acc.max() * 100:.1f}), {like.mean() * 100:.1f} % without {', '.join(UNLIKE)} "
          f"({like.min() * 100:.1f}-{like.max() * 100:.1f}); records voted right "
          f"{right.min():.0f}-{right.max():.0f}")
    print("\neach record's windows right in each draw (* its vote wrong):")
    print(record_table(list(range(first, first + n)), votes,
                       {name: len(F) for name, (F, _) in records.items()}))


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--spec", default=str(ROOT / "config/datasets/cwru_sim_to_real.yaml"))
    p.add_argument("--out", default=str(ROOT / "datasets/sim_to_real"))
    p.add_argument("--data", default=str(ROOT.parent / "shared/data/cwru"))
    p.add_argument("--workers", type=int, default=os.cpu_count() or 2)
    p.add_argument("--window", type=int, default=4096, help="samples per window (12 kHz)")
    p.add_argument("--high-pass", type=float, default=HIGH_PASS_HZ, metavar="HZ",
                   help="the features' high-pass (default: monitor/features.HIGH_PASS_HZ, "
                        "0: the raw windows)")
    p.add_argument("--draws", type=int, default=0, metavar="N",
                   help="the benchmark over N datasets, the spec's seed and the N - 1 after")
    p.add_argument("--without", default="", metavar="NAMES",
                   help="comma-separated features the classifier does not see (e.g. log_rms, "
                        "the one that depends on the sensor's calibration)")
    add_set_option(p)
    a = p.parse_args()
    a.sets = parse_sets(p, a.set)
    a.drop = tuple(filter(None, a.without.split(",")))
    try:
        kept(FEATURES, a.drop)
    except ValueError as e:
        p.error(str(e))
    print(f"{time.strftime('%Y-%m-%d %H:%M')}, {platform.node()}, {os.cpu_count()} cores")
    if a.draws > 0:
        draws(a, a.draws)
        return
    build_dataset(spec_of(a), Path(a.out), a.workers)
    t0 = time.monotonic()
    X, y, rep, _ = simulated(Path(a.out), a.window, a.high_pass)
    records = real(Path(a.data), a.window, a.high_pass)
    X, records, names = without(X, records, FEATURES, a.drop)
    print(f"features: {len(y)} simulated windows ({dict(Counter(y))}), "
          f"{sum(len(F) for F, _ in records.values())} real windows of {len(records)} "
          f"records, {a.window} samples each ({time.monotonic() - t0:.0f} s)")
    res = evaluate(X, y, rep, records)
    top = sorted(res["importances"].items(), key=lambda kv: -kv[1])[:8]
    print("most important features: " + ", ".join(f"{names[i]} {v:.3f}" for i, v in top))
    print_gaps(gaps(X, y, records, names), res["importances"], names)


if __name__ == "__main__":
    main()
