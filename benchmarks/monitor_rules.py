"""The reference monitor's fault-type rules for the CWRU rig, set on its simulated dataset only
(issue 26, item 5), then shown on the real records.

    .venv/bin/python benchmarks/monitor_rules.py [--spec config/datasets/cwru_sim_to_real.yaml]
        [--out datasets/sim_to_real] [--workers 2] [--window 1] [--data ../shared/data/cwru]
        [--write] [--set NAME=VALUE ...]

1. builds (or resumes) the labelled dataset of the calibrated rig with `bearing-sim dataset`
   (the sim-to-real benchmark's: healthy and the three fault types at three sizes, the outer
   race at three positions, four speeds, two repeats);
2. runs every ``--window`` of every run through the monitor's analysis and chooses the rules
   by the procedure of bearing_sim_ros/monitor/tuning.py (the naming thresholds of best
   balanced accuracy on the simulated windows; a call is strong above every ratio with
   which a simulated window was named a wrong fault);
3. with those rules, analyses every ``--window`` of the fourteen real records as the monitor
   node and `bearing-sim analyze --window` do, and prints each record's calls (strong or
   weak) and its vote;
4. ``--write``: config/monitor/cwru_6205.yaml, the rules as the monitor's parameters (its
   bearing_monitor section), for the node and for `bearing-sim analyze --monitor`.

The real records are read only in step 3. docs/validation.md records a run.
"""

from __future__ import annotations

import argparse
import time
from collections import Counter
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
RULES_FILE = ROOT / "config" / "monitor" / "cwru_6205.yaml"


def simulated(out: Path, window: float):
    from sim_to_real import LABEL

    from bearing_sim_ros.monitor.diagnosis import FAULT_TYPES
    from bearing_sim_ros.monitor.tuning import Evidence, evidence
    from bearing_sim_ros.offline.cwru import frequencies
    from bearing_sim_ros.offline.dataset.reader import open_dataset

    parts, truth = [], []
    for r in open_dataset(out).runs():
        fr = frequencies(r.parameters)[1]
        ev = evidence(np.asarray(r.samples["housing_accel"], np.float64), r.sample_rate_hz,
                      fr, window)
        parts.append(ev)
        truth += [FAULT_TYPES.index(LABEL[r.labels["fault_type"]])] * len(ev.first)
    return Evidence.concatenate(parts), np.array(truth)


def real(data: Path, window: float):
    """{record: (evidence of its windows, class)} (the records as sim_to_real reads them)."""
    from sim_to_real import RATE, real_records, rig_frequencies

    from bearing_sim_ros.monitor.tuning import evidence

    fr = rig_frequencies()
    return {name: (evidence(x, RATE, fr, window), cls) for name, cls, x in real_records(data)}


def write_rules(rules, window: float, stamp: str) -> None:
    from bearing_sim_ros.monitor.configure import RULE_PARAMETERS

    RULES_FILE.parent.mkdir(parents=True, exist_ok=True)
    RULES_FILE.write_text(
        "# The reference monitor's fault-type rules for the CWRU rig (SKF 6205 at 1730-1797\n"
        "# rpm), set on the simulated dataset of config/datasets/cwru_sim_to_real.yaml alone\n"
        "# by benchmarks/monitor_rules.py (bearing_sim_ros/monitor/tuning.py: the naming\n"
        "# thresholds of best balanced accuracy on its windows; a call is strong evidence above\n"
        "# every ratio with which a simulated window was named a wrong fault), " + stamp + ".\n"
        "# For the bearing_monitor node (--params-file) and `bearing-sim analyze --monitor`;\n"
        "# the thresholds are for windows of this length.\n"
        "bearing_monitor:\n  ros__parameters:\n"
        f"    window: {window:g}\n"
        + "".join(f"    {name}: {getattr(rules, name):g}\n" for name in RULE_PARAMETERS))
    print(f"wrote {RULES_FILE}")


def main() -> None:
    import sys

    sys.path.insert(0, str(ROOT / "benchmarks"))
    from sim_to_real import add_set_option, build_dataset, parse_sets, spec_of

    from bearing_sim_ros.monitor.diagnosis import FAULT_TYPES
    from bearing_sim_ros.monitor.tuning import choose_rules, decide

    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--spec", default=str(ROOT / "config/datasets/cwru_sim_to_real.yaml"))
    p.add_argument("--out", default=str(ROOT / "datasets/sim_to_real"))
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--window", type=float, default=1.0, help="analysis window, s")
    p.add_argument("--data", default=str(ROOT.parent / "shared/data/cwru"))
    p.add_argument("--write", action="store_true", help=f"write {RULES_FILE.name}")
    add_set_option(p)
    a = p.parse_args()
    a.sets = parse_sets(p, a.set)
    if a.write and a.sets:
        p.error("--write derives the rules of the block in the four config/cwru_6205_*.yaml: "
                "write the --set values into those files first")
    stamp = time.strftime("%Y-%m-%d")
    print(f"{time.strftime('%Y-%m-%d %H:%M')}: rules on {a.window:g} s windows")
    build_dataset(spec_of(a), Path(a.out), a.workers)
    ev, truth = simulated(Path(a.out), a.window)
    rules, score = choose_rules(ev, truth)
    print(f"simulated windows: {len(truth)} ({dict(Counter(FAULT_TYPES[t] for t in truth))})")
    types = FAULT_TYPES[1:]
    print("rules: name at " + ", ".join(f"{k} {v:g}x" for k, v in zip(types, rules.lines))
          + f"; confirm {rules.confirm:g}x; strong from "
          + ", ".join(f"{k} {v:g}x" for k, v in zip(types, rules.strongs)))
    print(f"on the simulated windows: balanced accuracy {score['balanced_accuracy']:.3f}; "
          + ", ".join(f"{k} {v:.2f}" for k, v in score["per_class"].items()))
    lines = rules.lines
    print("\nreal records, each window analysed with these rules:")
    right = wrong_strong = windows = windows_right = 0
    for name, (rev, cls) in real(Path(a.data), a.window).items():
        code, top = decide(rev, lines)
        windows += len(code)
        windows_right += int(np.sum(code == FAULT_TYPES.index(cls)))
        calls = []
        for c, t in zip(code, top):
            f = FAULT_TYPES[int(c)]
            calls.append(f if c == 0 else f + (" strong" if t >= rules.strong_of(f) else " weak"))
        count = Counter(calls)
        vote = Counter(FAULT_TYPES[int(c)] for c in code).most_common(1)[0][0]
        bad = sum(n for k, n in count.items() if k.endswith("strong")
                  and not k.startswith(cls))
        right += vote == cls
        wrong_strong += bad > 0
        print(f"  {name:<24} {cls:<16} vote {vote:<16}"
              + ("" if vote == cls else " <- not named") + "   "
              + ", ".join(f"{k} {v}" for k, v in count.most_common())
              + (f"   ({bad} window(s) a wrong fault, strong)" if bad else ""))
    print(f"\nwindows named right: {windows_right} of {windows} "
          f"({100.0 * windows_right / max(windows, 1):.1f} %); records voted right: {right} of "
          f"14; records with a window named a wrong fault with strong evidence: {wrong_strong}")
    if a.write:
        write_rules(rules, a.window, stamp)


if __name__ == "__main__":
    main()
