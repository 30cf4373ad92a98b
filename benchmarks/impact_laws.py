"""An experiment on the impacts' force law: the fourteen CWRU records' figures, or an
outer-race defect's ringing per 30 degrees of the shaft's turn, with the trailing-edge
pulses of every fault replaced by another law (docs/validation.md, "Impact laws, tried").

    .venv/bin/python benchmarks/impact_laws.py --law none|static|unloaded|paper [--sectors]
                                               [--set NAME=VALUE ...]

Laws (each pulse keeps its time and its duration, only its peak changes; but ``paper`` and
``unloaded``, the model's own readings):

- ``paper``: the pulses as the scenario's `contact.impact_load` computes them (the model);
- ``none``: no pulses: the defect acts only as its sink, the ball's unload into it and reload
  out of it through the quasi-static solve (the reading of the defect as a path profile,
  Sawalhi & Randall, MSSP 22 (2008) 1924-1951);
- ``static``: each pulse's peak 2.5 F_co, the ball's load at the defect's entry: Eq. 16's
  limit for a striking velocity of zero (x_cmax = (A/B)^(2/3), so k_c x_cmax^1.5 = 2.5 F_co
  cos eta; cos eta >= 0.997 for the rig's three sizes): an impact that vanishes with the
  ball's load, as McFadden & Smith's (JSV 96 (1984) 69-82) load-modulated impulses do.
- ``unloaded``: the model's own reading ``contact.impact_load=unloaded`` (physics/faults/
  impact.py, docs/model.md; this script's experiment of 2026-12-21 before it became one):
  the static law on the load the defect takes off the ball rather than its whole load,
  2.5 (F_co - K_d (delta - h)_+^1.5) cos(eta) with delta = (F_co / K_n)^(2/3), each fault
  with its own constants. A defect shallower than the approach strikes with a load that
  grows as F_co^(1/3) h, a wider one with the whole F_co.

The law is set by replacing physics/faults/base.struck in this process for the outer race
and the moving defects (``unloaded`` by the parameter), and everything is simulated
here (no process pool). Without ``--sectors``: every record against its scenario
(benchmarks/cwru_compare.py --all, the files' seeds); with it:
config/cwru_6205_outer_race.yaml (and ``--set``) as benchmarks/sink_sectors.py measures it.
This is evidence for the docs: ``none`` and this ``static`` (the printed Eq. 16's pulse
durations with the static law's peaks) are no reading of the model.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cwru_compare  # noqa: E402
import sink_sectors  # noqa: E402

from bearing_sim_ros.config.files import parse_assignment  # noqa: E402
from bearing_sim_ros.offline.cwru import RECORDS, compare  # noqa: E402
from bearing_sim_ros.physics.faults import base  # noqa: E402
from bearing_sim_ros.physics.kernels.types import Pulses  # noqa: E402

#: the modules that call struck for their trailing-edge impacts
STRIKING = ("outer_race", "moving")


def law(name: str):
    """base.struck with its pulses' peaks given by the law ``name`` (``none`` or
    ``static``)."""
    original = base.struck

    def struck(t, ball, impacts, projection):
        part = original(t, ball, impacts, projection)
        if part is None:
            return part
        events, pulses = part
        if name == "none":
            return events, Pulses(pulses.t0, pulses.duration, pulses.peak * 0.0)
        kept = [m for m in impacts if m.force > 0.0 and m.contact_force > 0.0]
        ratio = np.array([2.5 * m.contact_force / m.force for m in kept])
        return events, Pulses(pulses.t0, pulses.duration, pulses.peak * ratio)

    return struck


def install(name: str) -> None:
    """base.struck replaced by the law ``name`` in the striking modules (``unloaded`` and
    ``paper`` are the model's own readings: nothing to replace)."""
    if name in ("unloaded", "paper"):
        return
    patched = law(name)
    for module in STRIKING:
        importlib.import_module(f"bearing_sim_ros.physics.faults.{module}").struck = patched


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--law", choices=("paper", "none", "static", "unloaded"), required=True)
    ap.add_argument("--sectors", action="store_true",
                    help="the outer race's ringing per 30 degrees of the shaft's turn")
    ap.add_argument("--seconds", type=float, default=1.0, help="with --sectors")
    ap.add_argument("--set", action="append", default=[], metavar="NAME=VALUE")
    a = ap.parse_args()
    install(a.law)
    if a.law == "unloaded":
        a.set.append("contact.impact_load=unloaded")
    print(f"# impact_laws  law {a.law}  set: {', '.join(a.set) or 'nothing'}")
    if a.sectors:
        for follow in ("true", "false"):
            v = sink_sectors.sectors([*a.set, f"forcing.load_following={follow}"], a.seconds,
                                     True)
            print(f"load_following {follow:5s} " + " ".join(f"{x:6.1f}" for x in v)
                  + f"   max/min {np.nanmax(v) / np.nanmin(v):5.1f}")
        return
    overrides = dict(parse_assignment(s) for s in a.set)
    results = compare(cwru_compare.DATA, cwru_compare.CONFIG, overrides, 0.0, None, RECORDS)
    ok = cwru_compare.print_table(results)
    print(f"{ok} of {7 * len(results)} figures within tolerance")


if __name__ == "__main__":
    main()
