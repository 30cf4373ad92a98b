"""An experiment on the impacts' force law: the fourteen CWRU records' figures, or an
outer-race defect's ringing per 30 degrees of the shaft's turn, with the trailing-edge
pulses of every fault replaced by another law (docs/validation.md, "Impact laws, tried").

    .venv/bin/python benchmarks/impact_laws.py --law none|static|unloaded|paper [--sectors]
                                               [--set NAME=VALUE ...]

Laws (each pulse keeps its time; but for ``unloaded`` also its duration, only its peak
changes):

- ``paper``: the pulses as the scenario's `contact.impact_load` computes them (the model);
- ``none``: no pulses: the defect acts only as its sink, the ball's unload into it and reload
  out of it through the quasi-static solve (the reading of the defect as a path profile,
  Sawalhi & Randall, MSSP 22 (2008) 1924-1951);
- ``static``: each pulse's peak 2.5 F_co, the ball's load at the defect's entry: Eq. 16's
  limit for a striking velocity of zero (x_cmax = (A/B)^(2/3), so k_c x_cmax^1.5 = 2.5 F_co
  cos eta; cos eta >= 0.997 for the rig's three sizes): an impact that vanishes with the
  ball's load, as McFadden & Smith's (JSV 96 (1984) 69-82) load-modulated impulses do.
- ``unloaded``: the static law on the load the defect takes off the ball rather than its
  whole load (2026-12-21): with the rings held, a ball of load F_co and Hertz approach
  delta = (F_co / K_n)^(2/3) keeps K_d (delta - h)^1.5 at the sink's depth h (K_n, K_d: the
  ball's constants on the race and in the defect, physics/derived.py), so the pulse's peak
  is 2.5 (F_co - K_d (delta - h)_+^1.5) cos(eta), its duration the static law's for that
  load; F_co's own pivot (Eq. 5-9) is kept. A defect shallower than the approach strikes
  with a load that grows as F_co^(1/3) h, a wider one with the whole F_co. K_n and K_d are
  those of the first record's scenario (the fourteen share the bearing).

The law is set by replacing physics/faults/base.struck (``unloaded``: faults/impact.impact)
in this process for the outer race and the moving defects, and everything is simulated
here (no process pool). Without ``--sectors``: every record against its scenario
(benchmarks/cwru_compare.py --all, the files' seeds); with it:
config/cwru_6205_outer_race.yaml (and ``--set``) as benchmarks/sink_sectors.py measures it.
This is evidence for the docs, not a reading of the model: no parameter selects these laws.
"""

from __future__ import annotations

import argparse
import dataclasses
import importlib
import os
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cwru_compare  # noqa: E402
import sink_sectors  # noqa: E402

from bearing_sim_ros.config.files import parse_assignment  # noqa: E402
from bearing_sim_ros.config.scenario import scenario_from_flat  # noqa: E402
from bearing_sim_ros.offline.cwru import RECORDS, compare, scenario_parameters  # noqa: E402
from bearing_sim_ros.physics.derived import derive  # noqa: E402
from bearing_sim_ros.physics.faults import base  # noqa: E402
from bearing_sim_ros.physics.faults import impact as impact_module  # noqa: E402
from bearing_sim_ros.physics.kernels.types import Pulses  # noqa: E402

#: the modules that call struck for their trailing-edge impacts
STRIKING = ("outer_race", "moving")
#: the modules that compute their impacts with faults/impact.impact
IMPACTING = ("outer_race", "inner_race", "rolling_element")


def law(name: str):
    """base.struck with its pulses' peaks given by the law ``name``."""
    original = base.struck

    def struck(t, ball, impacts, projection):
        part = original(t, ball, impacts, projection)
        if part is None or name == "paper":
            return part
        events, pulses = part
        if name == "none":
            return events, Pulses(pulses.t0, pulses.duration, pulses.peak * 0.0)
        kept = [m for m in impacts if m.force > 0.0 and m.contact_force > 0.0]
        ratio = np.array([2.5 * m.contact_force / m.force for m in kept])
        return events, Pulses(pulses.t0, pulses.duration, pulses.peak * ratio)

    return struck


def unloaded(kn: float, kn_defect: float):
    """faults/impact.impact with the static law on the load the defect takes off."""
    original = impact_module.impact

    def impact(contact_force, ball_mass, ball_radius, pivot_radius, v2, omega_b, geometry,
               edge_constant, reading="paper"):
        args = (ball_mass, ball_radius, pivot_radius, v2, omega_b, geometry, edge_constant)
        whole = original(contact_force, *args, reading="static")
        if contact_force <= 0.0:
            return whole
        approach = (contact_force / kn) ** (2.0 / 3.0)
        lost = contact_force - kn_defect * max(approach - geometry.max_sink, 0.0) ** 1.5
        if lost <= 0.0:
            return dataclasses.replace(whole, x_cmax=0.0, force=0.0, duration=0.0)
        part = original(lost, *args, reading="static")
        return dataclasses.replace(whole, x_cmax=part.x_cmax, force=part.force,
                                   duration=part.duration)

    return impact


def install(name: str, assignments: list[str]) -> None:
    if name == "unloaded":
        flat = {**scenario_parameters(RECORDS[1], Path(cwru_compare.CONFIG)),
                **dict(parse_assignment(s) for s in assignments)}
        d = derive(scenario_from_flat(flat).model)
        patched = unloaded(d.kn, d.kn_defect)
        for module in IMPACTING:
            importlib.import_module(f"bearing_sim_ros.physics.faults.{module}").impact = patched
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
    install(a.law, a.set)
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
