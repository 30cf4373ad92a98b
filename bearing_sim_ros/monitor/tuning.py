"""The monitor's fault-type rules set from simulated data (issue 26, item 5).

A machine's rules (monitor/diagnosis.Rules: the first line's ratio to the envelope floor that
names each fault type, and the ratio from which a call is strong evidence) are chosen on
windows of a labelled simulated dataset of that machine, never on real records:

1. :func:`evidence`: every window of every run through the monitor's own analysis (the
   spectral-kurtosis band, the envelope spectrum, its floor, each candidate's lines:
   monitor/analysis.BlockAnalyzer), kept as a table of, per fault type, the first line's
   ratio, the best confirming line's ratio and the first line's share of the envelope's mean;
2. :func:`decide`: the decision of monitor/diagnosis.diagnose on that table for any rules
   (its own decide, which takes any number of windows and rule sets at once);
3. :func:`choose_rules`: the line thresholds that give the best balanced accuracy over the
   dataset's classes (each class's share of windows named right, averaged) among those that
   call at least MIN_HEALTHY of the healthy windows healthy (a monitor that names a fault
   in one healthy window of ten is not used twice), searched over :data:`GRID` per fault
   type; of equal accuracy, the larger healthy share, then the larger thresholds (fewer
   calls); the confirming ratio and the modulation depth stay the defaults. A call is
   strong evidence from the largest first-line ratio with which a window of another class
   was named that fault (so that no simulated window is named a wrong fault with strong
   evidence), and at least the naming threshold.

``benchmarks/monitor_rules.py`` runs it on the CWRU rig's dataset and writes
config/monitor/cwru_6205.yaml.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np

from .analysis import BlockAnalyzer
from .diagnosis import DEFAULT_RULES, FAULT_TYPES, FaultFrequencies, Rules
from .diagnosis import decide as diagnosis_decide
from .features import windows

#: the fault types with lines, in the order of the evidence table's columns
TYPES = FAULT_TYPES[1:]
#: candidate naming thresholds (first line over the floor), per fault type
GRID = tuple(float(v) for v in (2.5, 3, 3.5, 4, 5, 6, 7, 8, 10, 12, 15, 20, 25, 30, 40, 50,
                                 60, 80, 100))
#: the least share of healthy windows the rules must call healthy
MIN_HEALTHY = 0.95


@dataclass(frozen=True)
class Evidence:
    """Per window and fault type (columns in :data:`TYPES` order): the first line's ratio to
    the floor, the best confirming line's ratio, the first line's amplitude; per window the
    envelope's mean (what monitor/diagnosis.decide reads)."""

    first: np.ndarray      # (windows, 3)
    confirm: np.ndarray    # (windows, 3)
    amplitude: np.ndarray  # (windows, 3)
    mean: np.ndarray       # (windows,)

    @staticmethod
    def concatenate(parts: list["Evidence"]) -> "Evidence":
        return Evidence(*(np.concatenate([getattr(p, k) for p in parts]) if parts
                          else np.zeros((0, 3) if k != "mean" else 0)
                          for k in ("first", "confirm", "amplitude", "mean")))


def evidence(x: np.ndarray, rate: float, fr: FaultFrequencies, window: float = 1.0
             ) -> Evidence:
    """The evidence of every whole ``window`` (s) of ``x`` (m/s^2), each analysed alone as
    the monitor analyses its window (the band by spectral kurtosis)."""
    rows, means = [], []
    for w in windows(np.asarray(x, dtype=np.float64), int(round(window * rate))):
        an = BlockAnalyzer(rate, fr.bpfo, window=window, frequencies=fr)
        an.attributable = False
        an.add_block(0, w)
        d = an.report().diagnosis
        if d is None or not d.evidence:
            continue
        rows.append([(d.evidence[t][0].ratio, max(ln.ratio for ln in d.evidence[t][1:]),
                      d.evidence[t][0].amplitude) for t in TYPES])
        means.append(d.mean_envelope)
    a = np.array(rows, dtype=np.float64).reshape(-1, 3, 3)
    return Evidence(a[:, :, 0], a[:, :, 1], a[:, :, 2], np.array(means, dtype=np.float64))


def decide(ev: Evidence, lines, confirm: float = DEFAULT_RULES.confirm,
           depth: float = DEFAULT_RULES.depth) -> tuple[np.ndarray, np.ndarray]:
    """(code, score) per window of monitor/diagnosis.decide, the monitor's own decision,
    with the naming thresholds ``lines`` (per fault type, :data:`TYPES` order; any leading
    shape, e.g. a grid of rule sets: the result has it in front)."""
    return diagnosis_decide(ev.first, ev.confirm, ev.amplitude, ev.mean, lines, confirm, depth)


def balanced_accuracy(code: np.ndarray, truth: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(balanced accuracy, healthy share right) of decisions ``code`` (leading shape, then
    windows) against the true codes ``truth`` over the classes present."""
    classes = np.unique(truth)
    shares = np.stack([np.mean(code[..., truth == c] == c, axis=-1) for c in classes], -1)
    healthy = shares[..., list(classes).index(0)] if 0 in classes else np.ones(code.shape[:-1])
    return shares.mean(axis=-1), healthy


def round_up(v: float) -> float:
    """The smallest number of two significant digits above ``v`` (> 0)."""
    step = 10.0 ** (math.floor(math.log10(v)) - 1)
    return float(f"{(math.floor(v / step) + 1) * step:.2g}")


def choose_rules(ev: Evidence, truth: np.ndarray, grid=GRID, min_healthy: float = MIN_HEALTHY
                 ) -> tuple[Rules, dict]:
    """The rules of the module's procedure for the evidence of labelled windows (``truth``:
    each window's class code, 0 healthy), and what they score on it. Raises ValueError if
    no rule set of the grid calls ``min_healthy`` of the healthy windows healthy."""
    truth = np.asarray(truth)
    combos = np.array(list(itertools.product(grid, repeat=3)))
    best = None
    for chunk in np.array_split(combos, max(1, len(combos) // 500)):
        code, _ = decide(ev, chunk)
        acc, healthy = balanced_accuracy(code, truth)
        for i in range(len(chunk)):
            if healthy[i] < min_healthy:
                continue
            key = (round(float(acc[i]), 9), round(float(healthy[i]), 9),
                   float(np.sum(np.log(chunk[i]))))
            if best is None or key > best[0]:
                best = (key, chunk[i])
    if best is None:
        raise ValueError(f"no rules of the grid call {min_healthy:.0%} of the healthy "
                         "windows healthy")
    lines = best[1]
    code, score = decide(ev, lines)
    strong = []
    for k in range(3):
        wrong = score[(code == k + 1) & (truth != k + 1)]
        strong.append(max(round_up(float(wrong.max())) if wrong.size else 0.0,
                          float(lines[k])))
    rules = Rules(float(lines[0]), float(lines[1]), float(lines[2]), DEFAULT_RULES.confirm,
                  *strong)
    acc, healthy = balanced_accuracy(code, truth)
    per_class = {FAULT_TYPES[int(c)]: float(np.mean(code[truth == c] == c))
                 for c in np.unique(truth)}
    return rules, {"balanced_accuracy": float(acc), "per_class": per_class}


__all__ = ["Evidence", "GRID", "MIN_HEALTHY", "TYPES", "balanced_accuracy", "choose_rules",
           "decide", "evidence", "round_up"]
