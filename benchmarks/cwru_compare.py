"""The CWRU rig side by side with the simulator: the same figures of the four real records
(../shared/data/cwru/) and of the model with the CWRU geometry, one shared parameter set and
each record's fault, with the issue's tolerances (issue "Match a real machine").

    .venv/bin/python benchmarks/cwru_compare.py [--seconds 3] [--set NAME=VALUE ...]

Figures (bearing_sim_ros/monitor/signature.py): rms, kurtosis, crest factor, the 10/50/90 %
points of the energy above 1 kHz, and the envelope spectrum's lines over its floor at the
fault frequency, 1X and FTF. Tolerances: kurtosis and crest factor +-50 %, energy median
+-15 %, envelope ratios within a factor 3, rms within a factor 2. ``--set`` changes the
shared parameters (the structure, noise, load, slip; never per record). Prints the table and
how many figures are within tolerance.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from bearing_sim_ros.config.files import parse_assignment
from bearing_sim_ros.config.scenario import scenario_from_flat
from bearing_sim_ros.monitor.diagnosis import FaultFrequencies
from bearing_sim_ros.monitor.signature import signature
from bearing_sim_ros.offline.recordings import read_recording
from bearing_sim_ros.physics.kinematics import kinematics
from bearing_sim_ros.stream.sample_stream import SampleStream

DATA = Path(__file__).resolve().parents[2] / "shared" / "data" / "cwru"
#: the rig's bearing and speed (README of the data), and the shared parameters identified so
#: far (docs/validation.md, "A real machine": a first step, not yet within the tolerances)
SHARED = {"bearing.n_balls": 9, "bearing.ball_diameter": 7.94e-3,
          "bearing.pitch_diameter": 39.04e-3, "speed_rpm": 1797.0, "radial_load": 200.0,
          "sensor.enabled": True, "slip.std": 0.01,
          "transmission.direct": 0.1, "transmission.mode1_hz": 3350.0,
          "transmission.mode1_damping": 0.015, "transmission.mode1_participation": 0.15,
          "transmission.machine_noise": 0.005, "transmission.noise_modulation": 0.5}
NONE = {"defect.enabled": False}
SIZE = {"length": 0.1778e-3, "depth": 0.2794e-3}  # 0.007 in EDM, 0.011 in deep
CASES = {
    "normal": ("1797_Normal.npz", 48000.0, NONE, "bpfo"),
    "outer race @6": ("1797_OR@6_7_DE12.npz", 12000.0,
                      {"defect.angle_deg": 0.0, **{f"defect.{k}": v for k, v in SIZE.items()}},
                      "bpfo"),
    "inner race": ("1797_IR_7_DE12.npz", 12000.0,
                   {**NONE, "inner_defect.enabled": True,
                    **{f"inner_defect.{k}": v for k, v in SIZE.items()}}, "bpfi"),
    "ball": ("1797_B_7_DE12.npz", 12000.0,
             {**NONE, "ball_defect.enabled": True,
              **{f"ball_defect.{k}": v for k, v in SIZE.items()}}, "2bsf"),
}


def simulate(flat: dict, seconds: float) -> np.ndarray:
    sc = scenario_from_flat(flat)
    stream = SampleStream(sc.model, sc.daq, max_block_samples=sc.node.max_block_samples,
                          origin_ns=0)
    return np.concatenate([b.rows["housing_accel"].astype(np.float64)
                           for blocks, _ in stream.run(seconds, 40000) for b in blocks])


def within(real, sim, kind: str) -> bool:
    if kind == "rel50":
        return abs(sim - real) <= 0.5 * abs(real)
    if kind == "rel15":
        return abs(sim - real) <= 0.15 * abs(real)
    factor = 2.0 if kind == "x2" else 3.0
    return real / factor <= sim <= real * factor


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seconds", type=float, default=3.0, help="simulated seconds per case")
    ap.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                    help="change a shared parameter")
    a = ap.parse_args()
    shared = {**SHARED, **dict(parse_assignment(s) for s in a.set)}
    kin = kinematics(shared["speed_rpm"], shared["bearing.pitch_diameter"],
                     shared["bearing.ball_diameter"], shared["bearing.n_balls"])
    fr = FaultFrequencies.of(kin)
    fault_hz = {"bpfo": kin.bpfo, "bpfi": kin.bpfi, "2bsf": 2 * kin.bsf}
    print(f"# cwru_compare  {time.strftime('%Y-%m-%d %H:%M')}  shared: "
          + ", ".join(f"{k}={v}" for k, v in shared.items() if k not in
                      ("bearing.n_balls", "bearing.ball_diameter", "bearing.pitch_diameter")))
    header = ("case", "", "rms", "kurt", "crest", "E10/50/90 kHz", "env fault/1X/FTF")
    print(f"{header[0]:14s} {header[1]:4s} {header[2]:>6s} {header[3]:>6s} {header[4]:>6s} "
          f"{header[5]:>16s} {header[6]:>18s}")
    ok = total = 0
    for case, (file, rate, fault, which) in CASES.items():
        real = read_recording(DATA / file, rate=rate)
        r = signature(real.accel, rate, fr, fault_hz[which])
        s = signature(simulate({**shared, **fault, "daq_rate": rate}, a.seconds), rate, fr,
                      fault_hz[which])
        checks = [within(r.rms, s.rms, "x2"), within(r.kurtosis, s.kurtosis, "rel50"),
                  within(r.crest, s.crest, "rel50"),
                  within(r.energy_hz[1], s.energy_hz[1], "rel15"),
                  within(r.env_fault, s.env_fault, "x3"), within(r.env_1x, s.env_1x, "x3"),
                  within(r.env_ftf, s.env_ftf, "x3")]
        ok += sum(checks)
        total += len(checks)
        for label, g in (("real", r), ("sim", s)):
            e = "/".join(f"{v / 1e3:.2f}" for v in g.energy_hz)
            env = f"{g.env_fault:.0f}/{g.env_1x:.0f}/{g.env_ftf:.0f}"
            print(f"{case if label == 'real' else '':14s} {label:4s} {g.rms:6.2f} "
                  f"{g.kurtosis:6.2f} {g.crest:6.2f} {e:>16s} {env:>18s}")
        marks = "".join("+" if c else "-" for c in checks)
        print(f"{'':14s} within tolerance (rms kurt crest E50 env fault 1X FTF): {marks}")
    print(f"{ok} of {total} figures within tolerance")


if __name__ == "__main__":
    main()
