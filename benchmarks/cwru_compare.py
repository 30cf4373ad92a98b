"""The CWRU rig side by side with the simulator: the same figures of the four real records
(../shared/data/cwru/) and of the calibrated scenarios config/cwru_6205_*.yaml (one shared
parameter set, each record's fault), with the calibration's tolerances (docs/validation.md,
"A real machine"; bearing_sim_ros/offline/cwru.py).

    .venv/bin/python benchmarks/cwru_compare.py [--seconds 0] [--set NAME=VALUE ...]
                                                [--seeds N] [--all] [--figures docs/figures]

Figures (bearing_sim_ros/monitor/signature.py): rms, kurtosis, crest factor, the 10/50/90 %
points of the energy above 1 kHz, and the envelope spectrum's lines over its floor at the
fault frequency, 1X and FTF. Tolerances: kurtosis and crest factor +-50 %, energy median
+-15 %, envelope ratios within a factor 3, rms within a factor 2. ``--set`` changes the
shared parameters of all four (the structure, noise, load, slip; never per record). Prints
the table and how many figures are within tolerance (with ``--all`` also how far each
record's kurtosis follows its 1X line: Spearman's rank correlation, real and simulated);
``--seeds N`` then runs the scenarios N more times, every random process
(offline.cwru.seed_set: the sensor's noise, the slip, the machine's vibration, the ball's
wander and rough rolling, the ball set's sizes) seeded 1..N, and prints how often each
figure is within and the range of its deviation (in units of its tolerance).
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from bearing_sim_ros.config.files import parse_assignment
from bearing_sim_ros.offline.cwru import (
    CASES,
    FIGURES,
    RECORDS,
    compare,
    impulsiveness,
    process_pool,
    seed_set,
    shared_parameters,
)

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT.parent / "shared" / "data" / "cwru"
CONFIG = ROOT / "config"


def print_table(results) -> int:
    header = ("case", "", "rms", "kurt", "crest", "E10/50/90 kHz", "env fault/1X/FTF")
    print(f"{header[0]:18s} {header[1]:4s} {header[2]:>6s} {header[3]:>6s} {header[4]:>6s} "
          f"{header[5]:>16s} {header[6]:>18s}")
    ok = 0
    for c in results:
        for label, g in (("real", c.real), ("sim", c.sim)):
            e = "/".join(f"{v / 1e3:.2f}" for v in g.energy_hz)
            env = f"{g.env_fault:.0f}/{g.env_1x:.0f}/{g.env_ftf:.0f}"
            print(f"{c.case.name if label == 'real' else '':18s} {label:4s} {g.rms:6.2f} "
                  f"{g.kurtosis:6.2f} {g.crest:6.2f} {e:>16s} {env:>18s}")
        marks = "".join("+" if w else "-" for w in c.within)
        ok += sum(c.within)
        print(f"{'':18s} within tolerance (rms kurt crest E50 env fault 1X FTF): {marks}")
    return ok


def print_impulsiveness(results) -> None:
    """Spearman's rank correlation of kurtosis with the envelope's 1X line over the faulty
    records, real and simulated: over all of them and over the outer races (whose defect
    stands still, so only the loading modulates its strikes)."""
    for label, kinds in (("faulty records", None), ("outer races", ("outer race",))):
        cells = []
        for side in ("real", "sim"):
            rho, n = impulsiveness(results, side, kinds)
            cells.append(f"{side} {rho:+.2f}")
        print(f"kurtosis against the 1X line, rank correlation over the {n} {label}: "
              + ", ".join(cells))


def print_seeds(results_by_seed) -> None:
    """How often each figure is within over the seed sets, and its deviations' range."""
    n = len(results_by_seed)
    print(f"over {n} seed sets (1..{n}): within / deviation in tolerances, "
          "min..max")
    labels = [label for label, _ in FIGURES]
    print(f"{'case':18s} " + " ".join(f"{lab:>15s}" for lab in labels))
    total = 0
    for i, c in enumerate(results_by_seed[0]):
        errs = [r[i].errors for r in results_by_seed]
        cells = []
        for k in range(len(labels)):
            col = [e[k] for e in errs]
            inside = sum(abs(e) <= 1.0 for e in col)
            total += inside
            cells.append(f"{inside}/{n} {min(col):+.2f}..{max(col):+.2f}")
        print(f"{c.case.name:18s} " + " ".join(f"{cell:>15s}" for cell in cells))
    print(f"{total} of {7 * len(results_by_seed[0]) * n} figures within tolerance")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seconds", type=float, default=0.0,
                    help="simulated seconds per case (0: as long as the real record)")
    ap.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                    help="change a shared parameter of the four scenarios")
    ap.add_argument("--seeds", type=int, default=0, metavar="N",
                    help="then N more runs, every random process seeded 1..N")
    ap.add_argument("--workers", type=int, default=2,
                    help="processes simulating the four cases (the same figures)")
    ap.add_argument("--all", action="store_true",
                    help="all fourteen records (each scenario file at the record's fault size "
                         "and position), not the calibration's four")
    ap.add_argument("--figures", metavar="DIR",
                    help="also draw the overlays of each case into DIR (cwru_6205_*.png)")
    a = ap.parse_args()
    overrides = dict(parse_assignment(s) for s in a.set)
    shared = {**shared_parameters(CONFIG), **overrides}
    print(f"# cwru_compare  {time.strftime('%Y-%m-%d %H:%M')}  shared: "
          + ", ".join(f"{k}={v}" for k, v in sorted(shared.items())))
    with process_pool(a.workers) as pool:
        cases = RECORDS if a.all else CASES
        results = compare(DATA, CONFIG, overrides, a.seconds, pool, cases)
        ok = print_table(results)
        print(f"{ok} of {7 * len(results)} figures within tolerance", flush=True)
        if a.all:
            print_impulsiveness(results)
        if a.seeds > 0:
            print_seeds([compare(DATA, CONFIG, {**overrides, **seed_set(s)}, a.seconds, pool,
                                 cases) for s in range(1, a.seeds + 1)])
    if a.figures:
        from bearing_sim_ros.plots.cwru import make_cwru

        for p in make_cwru(a.figures, DATA, CONFIG, overrides):
            print(f"wrote {p}")


if __name__ == "__main__":
    main()
