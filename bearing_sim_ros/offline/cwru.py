"""The CWRU rig side by side with the simulator (docs/validation.md, "A real machine"): the
four real records of the SKF 6205 at 1797 rpm (the data's README) and the calibrated
scenarios ``config/cwru_6205_*.yaml``, compared by the figures of
:mod:`bearing_sim_ros.monitor.signature` with the tolerances of the calibration:

- rms within a factor 2, kurtosis and crest factor within +-50 %, the median of the energy
  above 1 kHz within +-15 %, the envelope spectrum's lines over its floor at the fault
  frequency, 1X and FTF within a factor 3.

``benchmarks/cwru_compare.py`` prints the table, ``benchmarks/cwru_identify.py`` identifies
the shared parameters, the tests assert the tolerances.
"""

from __future__ import annotations

import math
import multiprocessing as mp
from concurrent.futures import Executor, ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterable, Mapping, Sequence

import numpy as np

from ..config.files import read_parameter_file
from ..config.scenario import scenario_from_flat
from ..monitor.diagnosis import FaultFrequencies
from ..monitor.signature import Signature, signature
from ..physics.kinematics import Kinematics, kinematics
from ..stream.sample_stream import SampleStream
from .dataset.spec import REPEAT_SEEDS
from .recordings import read_recording


@dataclass(frozen=True)
class Case:
    """One record of the rig and the scenario that models it."""

    name: str
    record: str        # file in the data directory
    rate: float        # its sampling rate (Hz)
    config: str        # the scenario's parameter file in config/
    fault: str         # the line the envelope is read at: bpfo, bpfi or 2bsf
    kind: str          # its class: healthy, outer race, inner race, rolling element
    #: the record's fault as parameters over its scenario file (size, position): the only
    #: per-record inputs (issue 26)
    own: tuple[tuple[str, Any], ...] = ()


CASES = (Case("normal", "1797_Normal.npz", 48000.0, "cwru_6205_normal.yaml", "bpfo",
              "healthy"),
         Case("outer race @6", "1797_OR@6_7_DE12.npz", 12000.0, "cwru_6205_outer_race.yaml",
              "bpfo", "outer race"),
         Case("inner race", "1797_IR_7_DE12.npz", 12000.0, "cwru_6205_inner_race.yaml",
              "bpfi", "inner race"),
         Case("ball", "1797_B_7_DE12.npz", 12000.0, "cwru_6205_ball.yaml", "2bsf",
              "rolling element"))


#: inches of the records' fault sizes (the data's README), in m
INCH = 0.0254


def _record(kind: str, size_mils: int, clock: int = 6) -> Case:
    """A faulty record of the rig at 1797 rpm: ``kind`` OR / IR / B, its size in thousandths
    of an inch, an outer race's position on the clock (6: the load zone's centre, 3:
    orthogonal to it, 12: opposite)."""
    config, fault, group = {"OR": ("cwru_6205_outer_race.yaml", "bpfo", "defect."),
                            "IR": ("cwru_6205_inner_race.yaml", "bpfi", "inner_defect."),
                            "B": ("cwru_6205_ball.yaml", "2bsf", "ball_defect.")}[kind]
    own: list[tuple[str, Any]] = [(group + "length", size_mils * 1e-3 * INCH)]
    name = {"OR": f"outer race @{clock}", "IR": "inner race", "B": "ball"}[kind]
    label = {"OR": "outer race", "IR": "inner race", "B": "rolling element"}[kind]
    tag = f"OR@{clock}" if kind == "OR" else kind
    if kind == "OR":
        own.append(("defect.angle_deg", {6: 0.0, 3: 90.0, 12: 180.0}[clock]))
    return Case(f"{name} {size_mils:03d}", f"1797_{tag}_{size_mils}_DE12.npz", 12000.0, config,
                fault, label, tuple(own))


#: all fourteen records of ../shared/data/cwru/ (README), each its scenario file with the
#: record's fault size and position: the calibration's four (CASES) are among them
RECORDS = (CASES[0],
           *(_record("OR", s, 6) for s in (7, 14, 21)),
           *(_record("OR", s, c) for c in (3, 12) for s in (7, 21)),
           *(_record("IR", s) for s in (7, 14, 21)),
           *(_record("B", s) for s in (7, 14, 21)))

#: the parameter groups that make a case's fault, and the names that are the record's own
#: (everything else is shared by the four)
FAULT_GROUPS = ("defect.", "inner_defect.", "ball_defect.")
OWN = ("scenario", "daq_rate")

#: (label, tolerance) of the figures compared, in the order of :func:`figures`
FIGURES = (("rms", "x2"), ("kurtosis", "rel50"), ("crest", "rel50"), ("E50", "rel15"),
           ("env fault", "x3"), ("env 1X", "x3"), ("env FTF", "x3"))


def figures(s: Signature) -> tuple[float, ...]:
    return (s.rms, s.kurtosis, s.crest, s.energy_hz[1], s.env_fault, s.env_1x, s.env_ftf)


def error(real: float, sim: float, kind: str) -> float:
    """The deviation of ``sim`` from ``real`` in units of the tolerance ``kind``: |e| <= 1
    is within (relative tolerances as written, factors on a log scale)."""
    if kind in ("rel50", "rel15"):
        return (sim - real) / (abs(real) * (0.5 if kind == "rel50" else 0.15))
    if sim <= 0.0 or real <= 0.0:
        return math.inf
    return math.log(sim / real) / math.log(2.0 if kind == "x2" else 3.0)


@dataclass(frozen=True)
class Comparison:
    case: Case
    real: Signature
    sim: Signature

    @property
    def errors(self) -> tuple[float, ...]:
        return tuple(error(r, s, kind) for r, s, (_, kind) in
                     zip(figures(self.real), figures(self.sim), FIGURES))

    @property
    def within(self) -> tuple[bool, ...]:
        return tuple(abs(e) <= 1.0 for e in self.errors)


def impulsiveness(results: Sequence[Comparison], side: str = "real",
                  kinds: Iterable[str] | None = None) -> tuple[float, int]:
    """(Spearman's rank correlation, count) of the kurtosis with the envelope's 1X line
    over the faulty records of ``results`` (those of ``kinds``, default every fault),
    of the real records (``side`` "real") or of the simulation ("sim"): how far a
    record's impulsiveness follows its once-per-revolution modulation (docs/validation.md,
    "The records' impulsiveness follows their 1X line"). NaN with fewer than three."""
    from scipy.stats import spearmanr

    kinds = None if kinds is None else tuple(kinds)  # once: an iterator is read once
    keep = [c for c in results if c.case.kind != "healthy"
            and (kinds is None or c.case.kind in kinds)]
    if len(keep) < 3:
        return math.nan, len(keep)
    sig = [getattr(c, side) for c in keep]
    rho = spearmanr([g.kurtosis for g in sig], [g.env_1x for g in sig])[0]
    return float(rho), len(keep)


def scenario_parameters(case: Case, config_dir: Path,
                        overrides: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """The case's flat parameters: its file, the record's own fault (size, position), then
    ``overrides`` (shared changes)."""
    return {**read_parameter_file(Path(config_dir) / case.config), **dict(case.own),
            **(overrides or {})}


def frequencies(flat: Mapping[str, Any]) -> tuple[Kinematics, FaultFrequencies]:
    """The kinematics and the monitor's fault frequencies of a scenario's flat parameters."""
    kin = kinematics(float(flat["speed_rpm"]), float(flat["bearing.pitch_diameter"]),
                     float(flat["bearing.ball_diameter"]), int(flat["bearing.n_balls"]))
    return kin, FaultFrequencies.of(kin)


#: seconds simulated and dropped before a case's signal: the model starts from the static
#: equilibrium without the shaft forcing, and its start-up (a ring of the path, up to 20x the
#: running rms with a strong forcing) is not in a record of a running machine
SETTLE = 0.1


def fault_frequency(case: Case, kin) -> float:
    """The rate (Hz) at which ``case``'s fault strikes, of the bearing's kinematics ``kin``
    (physics/kinematics.Kinematics): BPFO, BPFI or 2 x BSF."""
    return {"bpfo": kin.bpfo, "bpfi": kin.bpfi, "2bsf": 2.0 * kin.bsf}[case.fault]


def simulate(flat: Mapping[str, Any], seconds: float, settle: float = SETTLE) -> np.ndarray:
    """The housing channel of ``seconds`` of the scenario (m/s^2), as a bag would hold it,
    after ``settle`` seconds of running."""
    sc = scenario_from_flat(dict(flat))
    stream = SampleStream(sc.model, sc.daq, max_block_samples=sc.node.max_block_samples,
                          origin_ns=0)
    x = np.concatenate([b.rows["housing_accel"].astype(np.float64)
                        for blocks, _ in stream.run(seconds + settle, 40000) for b in blocks])
    return x[int(round(settle * sc.daq.daq_rate)):]


def compare_case(case: Case, data_dir: Path, config_dir: Path,
                 overrides: Mapping[str, Any] | None = None, seconds: float = 0.0
                 ) -> Comparison:
    """The real record's figures and the scenario's, simulated as long as the record (or
    ``seconds``) at the record's rate."""
    flat = {**scenario_parameters(case, config_dir, overrides), "daq_rate": case.rate}
    kin, fr = frequencies(flat)
    fault_hz = fault_frequency(case, kin)
    real = read_recording(Path(data_dir) / case.record, rate=case.rate)
    sim = simulate(flat, seconds or real.accel.size / case.rate)
    return Comparison(case, signature(real.accel, case.rate, fr, fault_hz),
                      signature(sim, case.rate, fr, fault_hz))


def process_pool(workers: int) -> ProcessPoolExecutor:
    """A pool for :func:`compare`: ``workers`` processes started afresh ("spawn": each
    child loads what it needs, not a copy of the parent's tables; a fork works too since the
    table fill is fork-safe, physics/kernels/blocks.py)."""
    return ProcessPoolExecutor(max(int(workers), 1), mp_context=mp.get_context("spawn"))


def compare(data_dir: Path, config_dir: Path, overrides: Mapping[str, Any] | None = None,
            seconds: float = 0.0, pool: Executor | None = None,
            cases: tuple[Case, ...] = CASES) -> list[Comparison]:
    """The ``cases`` (the calibration's four by default, :data:`RECORDS` all fourteen), in
    their order; in ``pool``'s processes if given (the same figures: every case is
    seeded)."""
    if pool is None:
        return [compare_case(c, data_dir, config_dir, overrides, seconds) for c in cases]
    jobs = [pool.submit(compare_case, c, data_dir, config_dir, overrides, seconds)
            for c in cases]
    return [j.result() for j in jobs]


def seed_set(seed: int) -> dict[str, int]:
    """Every random process of a scenario seeded ``seed`` (the dataset's repeats'
    REPEAT_SEEDS: the sensor's noise, the slip, the machine's vibration, the ball's wander
    and rough rolling, the ball set's sizes: another bearing of the same lot); the scenario
    files seed them 0."""
    return dict.fromkeys(REPEAT_SEEDS, int(seed))


def shared_parameters(config_dir: Path) -> dict[str, Any]:
    """The parameters the four scenarios share (all but their faults, names and rates); raises
    ValueError if the files disagree on one."""
    shared: dict[str, Any] | None = None
    for case in CASES:
        flat = {k: v for k, v in read_parameter_file(Path(config_dir) / case.config).items()
                if not k.startswith(FAULT_GROUPS) and k not in OWN}
        if shared is None:
            shared = flat
        elif flat != shared:
            diff = sorted(k for k in set(flat) | set(shared) if flat.get(k) != shared.get(k))
            raise ValueError(f"{case.config} differs from {CASES[0].config} in {diff}")
    return shared or {}


__all__ = ["CASES", "RECORDS", "Case", "Comparison", "FAULT_GROUPS", "FIGURES", "OWN", "compare",
           "compare_case", "error", "fault_frequency", "figures", "frequencies", "impulsiveness",
           "process_pool", "scenario_parameters", "seed_set", "shared_parameters", "simulate"]
