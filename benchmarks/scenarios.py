"""The scenarios a benchmark measures side by side: the default one, then every ``--params``
file (issue 27, item 6: the realistic machine beside the paper's).

    ap = argparse.ArgumentParser(); add_params_argument(ap)
    for label, files in measured(ap.parse_args()): ...

A scenario is a list of parameter files (the default scenario: none); a benchmark adds its
own ``name=value`` assignments (its DAQ rate) through :func:`scenario`.
"""

from __future__ import annotations

import argparse
import contextlib
import subprocess
import tempfile
from pathlib import Path

from bearing_sim_ros.config.scenario import Scenario, load_scenario

ROOT = Path(__file__).resolve().parents[1]

#: the realistic scenario the docs report beside the default one
CWRU = "config/cwru_6205_outer_race.yaml"


def add_params_argument(ap: argparse.ArgumentParser) -> None:
    ap.add_argument("--params", action="append", default=[], metavar="FILE",
                    help="a scenario's parameter file measured beside the default scenario "
                         f"(repeatable; e.g. {CWRU})")


def measured(args: argparse.Namespace) -> list[tuple[str, list[str]]]:
    """(label, parameter files) of the default scenario and of each --params file."""
    return [("default", [])] + [(Path(f).stem, [f]) for f in args.params]


def scenario(files: list[str], *assignments: str) -> Scenario:
    return load_scenario(files, list(assignments))


def node_arguments(files: list[str]) -> list[str]:
    """The ``--ros-args`` that start a node on these parameter files."""
    out: list[str] = []
    for f in files:
        out += ["--params-file", str(Path(f).resolve())]
    return out


@contextlib.contextmanager
def reference_tree(ref: str):
    """A git worktree of revision ``ref`` of this repository (detached, in a temporary
    directory, removed at the end): a benchmark runs it beside this tree, in child
    processes with PYTHONPATH set to it (the same interpreter and packages)."""
    with tempfile.TemporaryDirectory() as tmp:
        wt = Path(tmp) / "ref"
        subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", str(wt), ref],
                       check=True, capture_output=True)
        try:
            yield wt
        finally:
            subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(wt)],
                           capture_output=True)


__all__ = ["CWRU", "ROOT", "add_params_argument", "measured", "node_arguments",
           "reference_tree", "scenario"]
