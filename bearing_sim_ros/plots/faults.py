"""Figures of the fault types and imperfections beyond the paper (docs/validation.md, "Other
faults"): envelope spectra of each fault type for the paper's bearing and the CWRU 6205,
the impact-interval spread with slip, the shaft-forcing lines against the structure's
response, and a run-to-failure trend. Drawn by ``bearing-sim figures``.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..monitor.analysis import amplitude_spectrum, envelope, kurtosis, line_amplitude
from ..monitor.diagnosis import FaultFrequencies, diagnose
from ..physics.kinematics import kinematics
from ..physics.modes import housing_response
from ..physics.parameters import ModelParameters
from ..physics.schedule import CageSchedule, SlipClock
from ..physics.simulator import Simulator
from .common import daq_signal, plt_module, save

RATE = 51200.0
#: the paper's bearing (Hertz constants, the default) and the CWRU drive-end 6205 at 200 N
BASES = {"paper": ModelParameters().with_updates({"defect.enabled": False}),
         "cwru": ModelParameters().with_updates({
             "defect.enabled": False, "bearing.n_balls": 9, "bearing.ball_diameter": 7.94e-3,
             "bearing.pitch_diameter": 39.04e-3, "speed_rpm": 1797.0, "radial_load": 200.0})}
FAULTS = {"healthy": {}, "outer race": {"defect.enabled": True},
          "inner race": {"inner_defect.enabled": True},
          "rolling element": {"ball_defect.enabled": True}}


def fault_envelope(params: ModelParameters, seconds: float = 2.0):
    """(f, envelope spectrum, diagnosis, kinematics, signal) of the housing acceleration
    through the virtual DAQ at 51.2 kHz with the sensor model on, envelope band 2-10 kHz."""
    sim = Simulator(params, record="accel")
    c = sim.advance(seconds)
    x = daq_signal(c, RATE, params.dt, sensor=True)
    band = (2000.0, 10000.0)
    e = envelope(x, RATE, band)
    f, a = amplitude_spectrum(e, RATE)
    kin = sim.derived.kin
    return f, a, diagnose(f, a, FaultFrequencies.of(kin), float(e.mean())), kin, x


def envelope_figures(out: Path) -> list[Path]:
    plt = plt_module()
    paths = []
    for base_name, base in BASES.items():
        fig, axes = plt.subplots(len(FAULTS), 1, figsize=(9, 9))
        for ax, (name, upd) in zip(axes, FAULTS.items()):
            f, a, d, kin, x = fault_envelope(base.with_updates(upd))
            top = 2.4 * max(kin.bpfi, 2 * kin.bsf)
            sel = f <= top
            ax.plot(f[sel], a[sel], lw=0.7, color="k")
            for f0, col, lab in ((kin.bpfo, "tab:orange", "BPFO"), (kin.bpfi, "tab:red", "BPFI"),
                                 (2 * kin.bsf, "tab:green", "2 BSF"),
                                 (kin.ftf, "tab:purple", "FTF"), (kin.shaft_hz, "0.5", "f_s")):
                ax.axvline(f0, color=col, ls="--", lw=0.8, label=lab)
            ax.set_title(f"{base_name}: {name} (kurtosis {kurtosis(x):.1f}); monitor: "
                         f"{d.fault}", fontsize=9)
            ax.set_ylabel("envelope (m/s$^2$)")
        axes[0].legend(fontsize=7, ncol=5)
        axes[-1].set_xlabel("frequency (Hz)")
        fig.suptitle(f"Envelope spectra (2-10 kHz band, {RATE / 1e3:g} kHz, 2 s, sensor noise "
                     "on): "
                     f"{base_name} bearing", fontsize=10)
        paths.append(save(fig, out / f"faults_envelope_{base_name}.png"))
    return paths


def slip_figure(out: Path, std: float = 0.02) -> Path:
    """Histogram of the intervals between balls passing a fixed place, with and without slip
    (100 s of the schedule), and the envelope line at BPFO smeared by it."""
    plt = plt_module()
    p = BASES["paper"]
    kin = kinematics(p.speed_rpm, p.bearing.pitch_diameter, p.bearing.ball_diameter,
                     p.bearing.n_balls)
    dt = p.dt
    sch = CageSchedule(dt, 0, 0.0, kin.cage_speed, 0.0, 2 * math.pi * kin.shaft_hz, slip=std,
                       clock=SlipClock(0, int(round(0.1 / dt))))
    _, t = sch.crossings(0.5, 2 * math.pi / p.bearing.n_balls, 0, int(100.0 / dt))
    gaps = np.diff(t) * kin.bpfo
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.6))
    axes[0].hist(gaps, bins=60, color="tab:blue")
    axes[0].axvline(1.0, color="k", ls="--", lw=0.8)
    axes[0].set_xlabel("impact interval x BPFO")
    axes[0].set_title(f"slip.std {std:.0%}: spread {gaps.std() / gaps.mean():.2%} "
                      f"({gaps.size} intervals)", fontsize=9)
    for s, col in ((0.0, "k"), (std, "tab:blue")):
        f, a, _, _, _ = fault_envelope(p.with_updates({"defect.enabled": True,
                                                       "slip.std": s}))
        sel = f <= 4.5 * kin.bpfo
        axes[1].plot(f[sel], a[sel], lw=0.7, color=col, label=f"slip {s:.0%}")
    axes[1].set_xlabel("frequency (Hz)")
    axes[1].set_ylabel("envelope (m/s$^2$)")
    axes[1].legend(fontsize=8)
    axes[1].set_title("outer race: envelope lines at k BPFO smear with slip", fontsize=9)
    return save(fig, out / "faults_slip.png")


def forcing_figure(out: Path) -> Path:
    """1X and 2X housing lines of an unbalance and a misalignment against the structure's
    frequency response, over speed (grounded formulation: the housing on k_h)."""
    plt = plt_module()
    base = BASES["paper"].with_updates({"formulation": "grounded", "forcing.unbalance": 2e-3,
                                        "forcing.misalignment": 2e-4})
    speeds = [600.0, 1200.0, 1800.0, 2400.0, 3000.0]
    got1, got2, exp1, exp2 = [], [], [], []
    for rpm in speeds:
        p = base.with_updates({"speed_rpm": rpm})
        sim, free = Simulator(p, record="accel"), Simulator(
            p.with_updates({"forcing.unbalance": 0.0, "forcing.misalignment": 0.0}),
            record="accel")
        sim.advance(0.04)
        free.advance(0.04)
        # the forced response alone: the same run unforced subtracted (linear in the force)
        x = (sim.advance(0.5).housing_accel - free.advance(0.5).housing_accel)[::10]
        fs = rpm / 60.0
        got1.append(line_amplitude(x, 1 / (10 * p.dt), fs))
        got2.append(line_amplitude(x, 1 / (10 * p.dt), 2 * fs))
        exp1.append(2e-3 * (2 * math.pi * fs) ** 2 * housing_response(sim.derived, fs))
        exp2.append(1e6 * 2e-4 * housing_response(sim.derived, 2 * fs))
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(speeds, exp1, "k-", lw=0.8, label="1X, m_u e w^2 |H(w)|")
    ax.plot(speeds, got1, "o", color="tab:blue", label="1X simulated")
    ax.plot(speeds, exp2, "k--", lw=0.8, label="2X, k_c delta |H(2w)|")
    ax.plot(speeds, got2, "s", color="tab:red", label="2X simulated")
    ax.set_xlabel("speed (rpm)")
    ax.set_ylabel("housing line (m/s$^2$)")
    ax.set_yscale("log")
    ax.legend(fontsize=8)
    ax.set_title("Shaft forcing: 2 g m unbalance, 0.2 mm misalignment, k_c 1e6 N/m "
                 "(grounded)", fontsize=9)
    return save(fig, out / "faults_forcing.png")


def growth_figure(out: Path) -> Path:
    """A run to failure, accelerated: the outer-race defect grows from 0.5 to 2 mm over 3 s;
    its impact force and the waveform's kurtosis per 0.25 s."""
    plt = plt_module()
    p = BASES["paper"].with_updates({
        "defect.enabled": True, "defect.length": 0.5e-3, "growth.law": "exponential",
        "growth.time_constant": 3.0 / math.log(4.0), "growth.interval": 0.05,
        "growth.max_length": 2e-3})
    sim = Simulator(p, record="accel")
    t, length, force, kurt = [], [], [], []
    for _ in range(12):
        c = sim.advance(0.25)
        t.append(sim.time)
        length.append(sim.current_params.defect.length * 1e3)
        force.append(float(c.impacts.force.mean()) if len(c.impacts) else 0.0)
        kurt.append(kurtosis(daq_signal(c, RATE, p.dt)))
    fig, axes = plt.subplots(1, 3, figsize=(11, 3.4))
    for ax, y, lab in zip(axes, (length, force, kurt),
                          ("defect length (mm)", "mean F_imp (N)", "kurtosis (51.2 kHz)")):
        ax.plot(t, y, "o-", ms=3)
        ax.set_xlabel("time (s)")
        ax.set_ylabel(lab)
    fig.suptitle("Defect growth (exponential, 0.5 -> 2 mm in 3 s), paper bearing, 100 N",
                 fontsize=10)
    return save(fig, out / "faults_growth.png")


def make_faults(out: str | Path, progress=None) -> list[Path]:
    out = Path(out)
    steps = [envelope_figures, slip_figure, forcing_figure, growth_figure]
    paths: list[Path] = []
    for i, step in enumerate(steps):
        r = step(out)
        paths += r if isinstance(r, list) else [r]
        if progress:
            progress((i + 1) / len(steps))
    return paths


__all__ = ["fault_envelope", "make_faults"]
