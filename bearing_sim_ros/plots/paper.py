"""PNG counterparts of the paper's simulated figures (Figs. 10-19, 22-27).

    bearing-sim figures --out docs/figures

They use the 'paper' contact calibration (docs/validation.md). Waveforms mark N_LZ changes
(dotted) and impacts (red), spectra mark BPFO harmonics.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..monitor.analysis import amplitude_spectrum, line_amplitude
from ..physics.derived import derive
from ..physics.faults.outer_race import Impact
from ..physics.kernels.quasi_static import quasi_static
from ..physics.parameters import ModelParameters, ball_mass
from .common import daq_signal, mark_events, mark_harmonics, plt_module, save, simulate, waveform

#: the paper's scenarios: Table 1/2 with the 'paper' contact constants and Table 1's ball mass
PAPER = ModelParameters().with_updates({"contact.calibration": "paper",
                                        "bearing.ball_mass": 0.0027})
HEALTHY = PAPER.with_updates({"defect.enabled": False})
#: Figs. 11-19 are drawn for the default (physical) formulation and for Eq. 30 as printed
FORMULATION_SETS = (("rig", ""), ("paper", "_paper_formulation"))


def fig10(out: Path) -> Path:
    plt = plt_module()
    m = derive(HEALTHY)
    k = m.bearing
    n = k.n_balls
    psi = np.linspace(0, 2 * m.spacing, 2000)
    t = psi / m.kin.cage_speed
    cos_, off, kn = np.empty(n), np.empty(n), np.empty(n)
    res = [quasi_static(p, k, -1.0, cos_, off, kn) for p in psi]
    nlz = np.array([r[3] for r in res])
    ce = np.array([r[2] for r in res])
    fig, ax = plt.subplots(2, 2, figsize=(11, 7))
    for i in range(n):
        ang = np.degrees((psi + i * m.spacing + math.pi) % (2 * math.pi) - math.pi)
        ax[0, 0].plot(np.degrees(psi), ang, ".", ms=1, label=f"ball {i + 1}")
    ax[0, 0].set_xlabel("cage angle $\\psi$ (deg)")
    ax[0, 0].set_ylabel("ball angle from load line (deg)")
    ax[0, 0].set_title("(a) angular location of the balls", fontsize=9)
    ax[0, 0].legend(fontsize=6, markerscale=5, ncol=2)
    ax[0, 1].step(t, nlz, where="post")
    ax[0, 1].set_xlabel("time (s)")
    ax[0, 1].set_ylabel("N$_{LZ}$")
    ax[0, 1].set_title("(b) balls in the load zone, 100 N, 1500 rpm", fontsize=9)
    one = psi <= m.spacing
    ax[1, 0].step(psi[one], nlz[one], where="post")
    for x in (0.29638, 0.6):
        ax[1, 0].axvline(x, color="tab:red", ls=":", lw=0.8)
    ax[1, 0].set_xlabel("cage angle $\\psi$ (rad)")
    ax[1, 0].set_ylabel("N$_{LZ}$")
    ax[1, 0].set_title("(c) one ball spacing; red: the paper's switch angles", fontsize=9)
    ax[1, 1].plot(t, ce)
    ax[1, 1].set_xlabel("time (s)")
    ax[1, 1].set_ylabel("squeeze-film damping $c_e$ (N s/m)")
    ax[1, 1].set_title("(d) squeezed-film damping", fontsize=9)
    return save(fig, out / "fig10_configuration.png")


def fig11_13(out: Path, formulation: str = "rig", suffix: str = "") -> list[Path]:
    plt = plt_module()
    paths = []
    healthy = HEALTHY.with_updates({"formulation": formulation})
    tag = f" [{formulation} formulation]"
    c = simulate(healthy, 0.05, settle=0.04)
    fig, ax = plt.subplots(figsize=(11, 3.5))
    waveform(ax, c, "Fig. 11: healthy bearing, 1500 rpm, 100 N" + tag)
    ax.set_xlabel("time (s)")
    paths.append(save(fig, out / f"fig11_healthy_100N{suffix}.png"))
    fig, axs = plt.subplots(3, 1, figsize=(11, 9), sharex=True)
    for ax, load in zip(axs, (100.0, 500.0, 1000.0)):
        waveform(ax, simulate(healthy.with_updates({"radial_load": load}), 0.05, 0.04),
                 f"Fig. 12: healthy, 1500 rpm, {load:g} N" + tag)
    axs[-1].set_xlabel("time (s)")
    paths.append(save(fig, out / f"fig12_healthy_loads{suffix}.png"))
    fig, axs = plt.subplots(4, 1, figsize=(11, 11))
    for ax, rpm in zip(axs, (500.0, 1000.0, 1500.0, 2000.0)):
        p = healthy.with_updates({"radial_load": 1000.0, "speed_rpm": rpm})
        period = derive(p).kin.ball_pass_period
        waveform(ax, simulate(p, 3 * period, 2 * period),
                 f"Fig. 13: healthy, 1000 N, {rpm:g} rpm" + tag)
        ax.set_xlabel("time (s)")
    paths.append(save(fig, out / f"fig13_healthy_speeds{suffix}.png"))
    return paths


def impact_trajectory(imp: Impact, ball_mass: float, eta: float, edge_constant: float,
                      points: int = 400) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Eq. 15: (t, x, xdot) from first contact to the maximum compression."""
    a = 10.0 * imp.contact_force * math.cos(eta) / (7.0 * ball_mass)
    b = 4.0 * edge_constant / (7.0 * ball_mass)
    u = np.linspace(0.0, 1.0, points)
    x = imp.x_cmax * (1 - (1 - u) ** 2)  # dense near x_cmax, where xdot -> 0
    v = np.sqrt(np.maximum(imp.velocity ** 2 + a * x - b * x ** 2.5, 0.0))
    dt = np.diff(x) / np.maximum(0.5 * (v[1:] + v[:-1]), 1e-12)
    t = np.concatenate([[0.0], np.cumsum(dt)])
    return t, x, v


def fig14_15(out: Path) -> list[Path]:
    plt = plt_module()
    p = PAPER.with_updates({"radial_load": 1000.0})
    m = derive(p)
    imp = m.outer_race.impact
    t, x, v = impact_trajectory(imp, ball_mass(p), m.outer_race.geometry.eta, m.kn_edge)
    fig, ax = plt.subplots(1, 3, figsize=(13, 3.6))
    ax[0].plot(t * 1e6, x * 1e6)
    ax[0].set(xlabel="time from contact ($\\mu$s)", ylabel="compression x ($\\mu$m)",
              title=f"(a) x$_{{c,max}}$ = {imp.x_cmax * 1e6:.3f} $\\mu$m (paper 7.173)")
    ax[1].plot(t * 1e6, v)
    ax[1].set(xlabel="time from contact ($\\mu$s)", ylabel="velocity (m/s)",
              title=f"(b) v$_0$ = {imp.velocity:.4f} m/s (paper 0.6821)")
    ax[2].plot(x * 1e6, v)
    ax[2].set(xlabel="compression x ($\\mu$m)", ylabel="velocity (m/s)",
              title="(c) velocity against compression")
    for a_ in ax:
        a_.title.set_fontsize(9)
    fig.suptitle("Fig. 14: ball striking the trailing edge, 1500 rpm, 1000 N (Eq. 10-16)",
                 fontsize=10)
    paths = [save(fig, out / "fig14_impact_kinematics.png")]
    c = simulate(PAPER, 0.02, settle=0.045)
    k = derive(PAPER).bearing
    n = k.n_balls
    cos_, off, kn = np.empty(n), np.empty(n), np.empty(n)
    sel = slice(None, None, 20)
    hs = np.array([quasi_static(ps, k, -1.0, cos_, off, kn)[4] for ps in c.cage_angle[sel]])
    fig, ax = plt.subplots(2, 1, figsize=(11, 7), sharex=True)
    ax[0].step(c.t[sel], c.n_lz[sel], where="post", label="N$_{LZ}$")
    ax[0].set_ylabel("N$_{LZ}$")
    ax0 = ax[0].twinx()
    ax0.plot(c.t[sel], hs * 1e6, color="tab:purple", label="h$_s$")
    ax0.set_ylabel("ball sink h$_s$ ($\\mu$m)", color="tab:purple")
    for ti, f in zip(c.impacts.t, c.impacts.force):
        ax[0].annotate(f"F$_{{imp}}$ {f:.0f} N", (ti, 1.5), color="tab:red", fontsize=8)
        ax[0].axvline(ti, color="tab:red", lw=0.8)
    ax[0].set_title("Fig. 15a: N$_{LZ}$, ball sink and F$_{imp}$ (100 N, defect at 30 deg)",
                    fontsize=9)
    ax[1].plot(c.t[sel], c.squeeze_damping[sel])
    mark_events(ax[1], c.t, c.n_lz, c.impacts.t)
    ax[1].set(xlabel="time (s)", ylabel="squeeze-film damping (N s/m)")
    ax[1].set_title("Fig. 15b: squeezed-film damping drops while a ball is in the defect",
                    fontsize=9)
    paths.append(save(fig, out / "fig15_defect_configuration.png"))
    return paths


def fig16_19(out: Path, formulation: str = "rig", suffix: str = "") -> list[Path]:
    plt = plt_module()
    paths = []
    for name, upd in (("fig16_defect_100N", {}), ("fig17_defect_500N", {"radial_load": 500.0}),
                      ("fig18_defect_1000N", {"radial_load": 1000.0}),
                      ("fig19_defect_1p9deg", {"defect.angle_deg": 1.9})):
        p = PAPER.with_updates({**upd, "formulation": formulation})
        c = simulate(p, 0.035, settle=0.04)
        fig, ax = plt.subplots(figsize=(11, 3.6))
        waveform(ax, c, f"{name.split('_')[0].replace('fig', 'Fig. ')}: defect at "
                        f"{p.defect.angle_deg:g} deg, 1500 rpm, {p.radial_load:g} N "
                        f"[{formulation}] (red: impacts, dotted: N$_{{LZ}}$ changes)")
        ax.set_xlabel("time (s)")
        paths.append(save(fig, out / f"{name}{suffix}.png"))
    return paths


SIZES = (None, 0.5e-3, 1.0e-3, 1.5e-3, 2.0e-3)


def spectra_22_27(out: Path, seconds: float = 2.0) -> tuple[list[Path], dict]:
    """Simulated spectra at the paper's 640 Hz sampling (Figs. 22-26) and the 1X-4X
    BPFO amplitudes (Fig. 27)."""
    plt = plt_module()
    rate = 640.0
    paths, table = [], {}
    bpfo = derive(PAPER).kin.bpfo
    for i, size in enumerate(SIZES):
        p = HEALTHY if size is None else PAPER.with_updates({"defect.length": size})
        c = simulate(p, seconds + 0.06)
        x = daq_signal(c, rate, p.dt)
        f, spec = amplitude_spectrum(x, rate)
        label = "healthy" if size is None else f"a_d = {size * 1e3:g} mm"
        # at the exact line frequencies: the lines fall between the bins of 2 s
        table[label] = [line_amplitude(x, rate, k * bpfo) for k in range(1, 5)]
        fig, ax = plt.subplots(figsize=(9, 3.4))
        ax.plot(f, spec, lw=0.8)
        mark_harmonics(ax, bpfo, rate / 2)
        ax.set(xlabel="frequency (Hz)", ylabel="amplitude (m/s$^2$)", xlim=(0, rate / 2))
        ax.set_title(f"Fig. {22 + i}: simulated spectrum at 640 Hz, {label}, 1500 rpm, 100 N "
                     "(dashed: k x BPFO)", fontsize=9)
        stem = label.replace(" ", "").replace("=", "_")
        paths.append(save(fig, out / f"fig{22 + i}_spectrum_{stem}.png"))
    fig, axs = plt.subplots(1, 4, figsize=(13, 3.4))
    labels = list(table)
    for k, ax in enumerate(axs):
        ax.bar(range(len(labels)), [table[lb][k] for lb in labels], color="tab:blue")
        ax.set_xticks(range(len(labels)))
        ax.set_xticklabels([lb.replace("a_d = ", "") for lb in labels], rotation=45, fontsize=7)
        ax.set_title(f"({'abcd'[k]}) {k + 1}X BPFO", fontsize=9)
        ax.set_ylabel("amplitude (m/s$^2$)")
    fig.suptitle("Fig. 27 (simulated half): acceleration peaks at 1X-4X BPFO, 640 Hz sampling",
                 fontsize=10)
    paths.append(save(fig, out / "fig27_bpfo_peaks.png"))
    return paths, table


def make_all(out: str | Path, progress=None) -> tuple[list[Path], dict]:
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    steps = [lambda: [fig10(out)], lambda: fig14_15(out)]
    for formulation, suffix in FORMULATION_SETS:
        steps += [lambda f=formulation, s=suffix: fig11_13(out, f, s),
                  lambda f=formulation, s=suffix: fig16_19(out, f, s)]
    paths: list[Path] = []
    for i, step in enumerate(steps):
        paths += step()
        if progress:
            progress((i + 1) / (len(steps) + 1))
    spec_paths, table = spectra_22_27(out)
    from .faults import make_faults
    fault_paths = make_faults(out)
    if progress:
        progress(1.0)
    return paths + spec_paths + fault_paths, table


