"""PNG counterparts of the paper's simulated figures, and a plot of any recording.

    bearing-sim figures --out docs/figures
    bearing-sim plot bags/default_20261213_173436 --out run.png

matplotlib is an optional extra (``pip install .[figures]``); nothing else needs it.
Waveforms mark N_LZ changes (dotted) and impacts (red), spectra mark BPFO harmonics.
The paper's figures use the 'paper' contact calibration (docs/validation.md).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .daq.parameters import DaqParameters
from .daq.virtual_daq import VirtualDaq
from .errors import BearingSimError
from .monitor.analysis import amplitude_spectrum, envelope, harmonic_peaks
from .physics.defect import Impact
from .physics.kernels import quasi_static
from .physics.model import derive
from .physics.parameters import ModelParameters
from .physics.simulator import Chunk, Simulator

PAPER = ModelParameters().with_updates({"contact.calibration": "paper"})
HEALTHY = PAPER.with_updates({"defect.enabled": False})


def _plt():
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise BearingSimError("figures need matplotlib: pip install 'bearing_sim_ros[figures]' "
                              "(or .venv/bin/pip install matplotlib)") from None
    return plt


def simulate(params: ModelParameters, duration: float, settle: float = 0.0) -> Chunk:
    sim = Simulator(params)
    if settle:
        sim.advance(settle)
    return sim.advance(duration)


def mark_events(ax, t: np.ndarray, n_lz: np.ndarray, impact_t: np.ndarray) -> None:
    """Dotted lines where N_LZ changes, red lines at impacts."""
    changes = t[1:][np.diff(n_lz.astype(int)) != 0]
    for x in changes:
        ax.axvline(x, color="0.5", ls=":", lw=0.8)
    for x in impact_t:
        if t[0] <= x <= t[-1]:
            ax.axvline(x, color="tab:red", lw=0.8, alpha=0.7)


def _decimate(x: np.ndarray, keep: int = 20000) -> slice:
    return slice(None, None, max(1, x.size // keep))


def waveform(ax, c: Chunk, title: str, t0: float | None = None, t1: float | None = None) -> None:
    t = c.t
    sel = np.ones(t.size, bool) if t0 is None else (t >= t0) & (t <= t1)
    ts, a, n = t[sel], c.housing_accel[sel], c.n_lz[sel]
    s = _decimate(ts)
    ax.plot(ts[s], a[s], lw=0.6)
    mark_events(ax, ts, n, c.impacts.t)
    ax.set_ylabel("housing accel. (m/s$^2$)")
    ax.set_title(title, fontsize=9)
    ax2 = ax.twinx()
    ax2.step(ts[s], n[s], where="post", color="tab:green", lw=0.8)
    ax2.set_ylabel("N$_{LZ}$", color="tab:green")
    ax2.set_ylim(0, max(4, int(n.max()) + 1))


def daq_signal(c: Chunk, rate: float, dt: float) -> np.ndarray:
    daq = VirtualDaq(DaqParameters(daq_rate=rate), dt)
    return daq.process(c.housing_accel, c.shaft_accel, c.n_lz).housing_accel


def mark_harmonics(ax, bpfo: float, f_max: float) -> None:
    for k in range(1, int(f_max / bpfo) + 1):
        ax.axvline(k * bpfo, color="tab:orange", ls="--", lw=0.7, alpha=0.8)


# -- the paper's figures -------------------------------------------------------------
def fig10(out: Path) -> Path:
    plt = _plt()
    m = derive(HEALTHY)
    k = m.constants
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
    return _save(fig, out / "fig10_configuration.png")


def fig11_13(out: Path) -> list[Path]:
    plt = _plt()
    paths = []
    c = simulate(HEALTHY, 0.05, settle=0.04)
    fig, ax = plt.subplots(figsize=(11, 3.5))
    waveform(ax, c, "Fig. 11: healthy bearing, 1500 rpm, 100 N")
    ax.set_xlabel("time (s)")
    paths.append(_save(fig, out / "fig11_healthy_100N.png"))
    fig, axs = plt.subplots(3, 1, figsize=(11, 9), sharex=True)
    for ax, load in zip(axs, (100.0, 500.0, 1000.0)):
        waveform(ax, simulate(HEALTHY.with_updates({"radial_load": load}), 0.05, 0.04),
                 f"Fig. 12: healthy, 1500 rpm, {load:g} N")
    axs[-1].set_xlabel("time (s)")
    paths.append(_save(fig, out / "fig12_healthy_loads.png"))
    fig, axs = plt.subplots(4, 1, figsize=(11, 11))
    for ax, rpm in zip(axs, (500.0, 1000.0, 1500.0, 2000.0)):
        p = HEALTHY.with_updates({"radial_load": 1000.0, "speed_rpm": rpm})
        period = derive(p).kin.ball_pass_period
        waveform(ax, simulate(p, 3 * period, 2 * period), f"Fig. 13: healthy, 1000 N, {rpm:g} rpm")
        ax.set_xlabel("time (s)")
    paths.append(_save(fig, out / "fig13_healthy_speeds.png"))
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
    plt = _plt()
    p = PAPER.with_updates({"radial_load": 1000.0})
    m = derive(p)
    imp = m.impact
    t, x, v = impact_trajectory(imp, p.bearing.ball_mass, m.geometry.eta, m.kn_edge)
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
    paths = [_save(fig, out / "fig14_impact_kinematics.png")]
    c = simulate(PAPER, 0.02, settle=0.045)
    k = derive(PAPER).constants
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
    paths.append(_save(fig, out / "fig15_defect_configuration.png"))
    return paths


def fig16_19(out: Path) -> list[Path]:
    plt = _plt()
    paths = []
    for name, upd in (("fig16_defect_100N", {}), ("fig17_defect_500N", {"radial_load": 500.0}),
                      ("fig18_defect_1000N", {"radial_load": 1000.0}),
                      ("fig19_defect_1p9deg", {"defect.angle_deg": 1.9})):
        p = PAPER.with_updates(upd)
        c = simulate(p, 0.035, settle=0.04)
        fig, ax = plt.subplots(figsize=(11, 3.6))
        waveform(ax, c, f"{name.split('_')[0].replace('fig', 'Fig. ')}: defect at "
                        f"{p.defect.angle_deg:g} deg, 1500 rpm, {p.radial_load:g} N "
                        "(red: impacts, dotted: N$_{LZ}$ changes)")
        ax.set_xlabel("time (s)")
        paths.append(_save(fig, out / f"{name}.png"))
    return paths


SIZES = (None, 0.5e-3, 1.0e-3, 1.5e-3, 2.0e-3)


def spectra_22_27(out: Path, seconds: float = 2.0) -> tuple[list[Path], dict]:
    """Simulated spectra at the paper's 640 Hz sampling (Figs. 22-26) and the 1X-4X
    BPFO amplitudes (Fig. 27)."""
    plt = _plt()
    rate = 640.0
    paths, table = [], {}
    bpfo = derive(PAPER).kin.bpfo
    for i, size in enumerate(SIZES):
        p = HEALTHY if size is None else PAPER.with_updates({"defect.length": size})
        c = simulate(p, seconds + 0.06)
        x = daq_signal(c, rate, p.dt)
        f, spec = amplitude_spectrum(x, rate)
        label = "healthy" if size is None else f"a_d = {size * 1e3:g} mm"
        table[label] = harmonic_peaks(f, spec, bpfo)
        fig, ax = plt.subplots(figsize=(9, 3.4))
        ax.plot(f, spec, lw=0.8)
        mark_harmonics(ax, bpfo, rate / 2)
        ax.set(xlabel="frequency (Hz)", ylabel="amplitude (m/s$^2$)", xlim=(0, rate / 2))
        ax.set_title(f"Fig. {22 + i}: simulated spectrum at 640 Hz, {label}, 1500 rpm, 100 N "
                     "(dashed: k x BPFO)", fontsize=9)
        paths.append(_save(fig, out / f"fig{22 + i}_spectrum_{label.replace(' ', '').replace('=', '_')}.png"))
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
    paths.append(_save(fig, out / "fig27_bpfo_peaks.png"))
    return paths, table


def _save(fig, path: Path) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    import matplotlib.pyplot as plt
    plt.close(fig)
    return path


def make_all(out: str | Path) -> tuple[list[Path], dict]:
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    paths = [fig10(out), *fig11_13(out), *fig14_15(out), *fig16_19(out)]
    spec_paths, table = spectra_22_27(out)
    return paths + spec_paths, table


# -- plot of a recording ---------------------------------------------------------------
def load_recording(path: str | Path) -> dict:
    """Samples, rate, N_LZ, impacts and BPFO of a bag directory or a simulate .npz."""
    import json

    from .physics.parameters import from_flat
    p = Path(path)
    if p.is_dir():
        from .recorder.summary import read_stream
        s = read_stream(p)
        if not s.info:
            raise BearingSimError(f"{p} has no /bearing_sim/stream_info: not a bearing_sim bag")
        params = from_flat(s.info["parameters"])
        t0 = s.stamps[0] if len(s.stamps) else 0
        return {"x": s.housing, "rate": s.rate, "n_lz": s.n_lz,
                "t": np.arange(s.housing.size) / s.rate,
                "impacts": (s.impact_stamps - t0) * 1e-9, "bpfo": derive(params).kin.bpfo,
                "title": f"{p.name}: {params.speed_rpm:g} rpm, {params.radial_load:g} N, "
                         f"DAQ {s.rate:g} Hz"}
    if p.suffix == ".npz" and p.is_file():
        with np.load(p) as z:
            params = from_flat(json.loads(str(z["params"])))
            c = Chunk(0.0, float(z["dt"]), 0, z["housing_accel"], z["shaft_accel"], z["n_lz"],
                      z["cage_angle"])
            rate = 51200.0
            x = daq_signal(c, rate, float(z["dt"]))
            idx = np.minimum((np.arange(x.size) * (1 / rate) / float(z["dt"])).astype(int),
                             len(c) - 1)
            return {"x": x, "rate": rate, "n_lz": z["n_lz"][idx], "t": np.arange(x.size) / rate,
                    "impacts": z["impact_t"], "bpfo": float(z["bpfo"]),
                    "title": f"{p.name}: {params.speed_rpm:g} rpm, {params.radial_load:g} N "
                             f"(resampled to {rate:g} Hz)"}
    raise BearingSimError(f"{p} is neither a bag directory nor a bearing-sim simulate .npz")


def plot_recording(path: str | Path, out: str | Path) -> Path:
    plt = _plt()
    r = load_recording(path)
    x, rate, bpfo = r["x"], r["rate"], r["bpfo"]
    if x.size < 64:
        raise BearingSimError(f"{path} holds too few samples to plot ({x.size})")
    fig, ax = plt.subplots(3, 1, figsize=(11, 10))
    span = min(r["t"][-1], 3.5 / bpfo)
    sel = r["t"] <= span
    ax[0].plot(r["t"][sel], x[sel], lw=0.6)
    mark_events(ax[0], r["t"][sel], r["n_lz"][sel], r["impacts"])
    ax[0].set(xlabel="time from the first sample (s)", ylabel="housing accel. (m/s$^2$)")
    ax[0].set_title(r["title"] + " (red: impacts, dotted: N$_{LZ}$ changes)", fontsize=9)
    f, spec = amplitude_spectrum(x, rate)
    f_max = min(rate / 2, 20 * bpfo)
    ax[1].plot(f, spec, lw=0.7)
    mark_harmonics(ax[1], bpfo, f_max)
    ax[1].set(xlim=(0, f_max), xlabel="frequency (Hz)", ylabel="amplitude (m/s$^2$)")
    ax[1].set_title(f"spectrum (dashed: k x BPFO = {bpfo:.2f} Hz)", fontsize=9)
    hi = f > 10 * bpfo
    if hi.any() and rate / 2 > 20 * bpfo:
        fc = float(f[hi][np.argmax(spec[hi])])
        band = (max(fc / 1.5, 10 * bpfo), min(fc * 1.5, 0.45 * rate))
        fe, se = amplitude_spectrum(envelope(x, rate, band), rate)
        ax[2].plot(fe, se, lw=0.7)
        mark_harmonics(ax[2], bpfo, 10 * bpfo)
        ax[2].set(xlim=(0, 10 * bpfo), xlabel="frequency (Hz)", ylabel="envelope amplitude")
        ax[2].set_title(f"envelope spectrum, band {band[0]:.0f}-{band[1]:.0f} Hz around the "
                        "strongest resonance", fontsize=9)
    else:
        ax[2].text(0.5, 0.5, "sample rate too low for an envelope band above 10 x BPFO",
                   ha="center", transform=ax[2].transAxes)
    return _save(fig, Path(out))
