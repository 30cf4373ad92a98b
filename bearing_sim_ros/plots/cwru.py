"""The CWRU rig's records overlaid with the calibrated scenarios (docs/validation.md, "A real
machine"): per case the power spectrum, the envelope spectrum over its floor and a few
revolutions of waveform. Drawn by ``benchmarks/cwru_compare.py --figures DIR`` (the records
live outside the package).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from scipy.signal import welch

from ..monitor.analysis import amplitude_spectrum, envelope, spectral_kurtosis_band
from ..monitor.diagnosis import envelope_floor
from ..offline.cwru import CASES, Case, frequencies, scenario_parameters, simulate
from ..offline.recordings import read_recording
from .common import plt_module, save


def case_figure(case: Case, data_dir: Path, config_dir: Path, out: Path,
                overrides: dict | None = None) -> Path:
    plt = plt_module()
    flat = {**scenario_parameters(case, config_dir, overrides), "daq_rate": case.rate}
    kin, fr = frequencies(flat)
    real = read_recording(Path(data_dir) / case.record, rate=case.rate).accel
    real = real - real.mean()
    sim = simulate(flat, real.size / case.rate)
    sim = sim - sim.mean()
    fig, axes = plt.subplots(3, 1, figsize=(9, 9.5))
    ax = axes[0]
    for x, label, col in ((real, "CWRU record", "k"), (sim, "simulated", "tab:red")):
        f, p = welch(x, case.rate, nperseg=4096)
        ax.semilogy(f, p, lw=0.8, color=col, label=label)
    ax.set_xlim(0, min(case.rate / 2, 8000.0))
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("PSD ((m/s$^2$)$^2$/Hz)")
    ax.legend(fontsize=8)
    ax.set_title("power spectrum (Welch, 4096)", fontsize=9)

    ax = axes[1]
    top = 2.4 * max(kin.bpfi, 2 * kin.bsf)
    for x, label, col in ((real, "CWRU record", "k"), (sim, "simulated", "tab:red")):
        band = spectral_kurtosis_band(x, case.rate, 10.0 * fr.bpfo)
        fe, se = amplitude_spectrum(envelope(x, case.rate, band), case.rate)
        sel = fe <= top
        ax.plot(fe[sel], se[sel] / envelope_floor(fe, se, fr), lw=0.7, color=col,
                label=f"{label} (band {band[0] / 1e3:.1f}-{band[1] / 1e3:.1f} kHz)")
    for f0, col, lab in ((kin.bpfo, "tab:orange", "BPFO"), (kin.bpfi, "tab:blue", "BPFI"),
                         (2 * kin.bsf, "tab:green", "2 BSF"), (kin.ftf, "tab:purple", "FTF"),
                         (kin.shaft_hz, "0.5", "1X")):
        ax.axvline(f0, color=col, ls="--", lw=0.7, label=lab)
    ax.set_yscale("log")
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("envelope / floor")
    ax.legend(fontsize=7, ncol=4)
    ax.set_title("envelope spectrum over its floor (the monitor's band and floor)", fontsize=9)

    ax = axes[2]
    n = int(round(3.0 / kin.shaft_hz * case.rate))  # three revolutions
    t = np.arange(n) / case.rate * 1e3
    ax.plot(t, real[:n], lw=0.6, color="k", label="CWRU record")
    ax.plot(t, sim[:n], lw=0.6, color="tab:red", alpha=0.8, label="simulated")
    ax.set_xlabel("time (ms)")
    ax.set_ylabel("acceleration (m/s$^2$)")
    ax.legend(fontsize=8)
    ax.set_title("three revolutions", fontsize=9)
    fig.suptitle(f"CWRU 6205, 1797 rpm, {case.name}, {case.rate / 1e3:g} kHz: record "
                 f"{case.record}\nand the calibrated scenario config/{case.config}",
                 fontsize=10)
    name = case.config.replace(".yaml", ".png")
    return save(fig, Path(out) / name)


def make_cwru(out: str | Path, data_dir: Path, config_dir: Path,
              overrides: dict | None = None) -> list[Path]:
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    return [case_figure(c, data_dir, config_dir, out, overrides) for c in CASES]


__all__ = ["case_figure", "make_cwru"]
