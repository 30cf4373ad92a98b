"""A plot of any recording: waveform, spectrum and envelope spectrum.

    bearing-sim plot bags/default_20261213_173436 --out run.png
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import BearingSimError
from ..monitor.analysis import amplitude_spectrum, envelope
from ..offline.npz import read_npz
from ..offline.readback import read_stream
from ..physics.derived import derive
from ..physics.output import Chunk
from ..physics.parameters import from_flat
from .common import daq_signal, mark_events, mark_harmonics, plt_module, save


def load_recording(path: str | Path, progress=None) -> dict:
    """Samples, rate, N_LZ, impacts and BPFO of a bag directory or a simulate .npz."""
    p = Path(path)
    if p.is_dir():
        s = read_stream(p, progress=progress)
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
        z, params = read_npz(p)
        dt = float(z["dt"])
        c = Chunk(0.0, dt, 0, z["housing_accel"], z["shaft_accel"], z["n_lz"], z["cage_angle"])
        rate = 51200.0
        x = daq_signal(c, rate, dt)
        idx = np.minimum((np.arange(x.size) * (1 / rate) / dt).astype(int), len(c) - 1)
        return {"x": x, "rate": rate, "n_lz": z["n_lz"][idx], "t": np.arange(x.size) / rate,
                "impacts": z["impact_t"], "bpfo": float(z["bpfo"]),
                "title": f"{p.name}: {params.speed_rpm:g} rpm, {params.radial_load:g} N "
                         f"(resampled to {rate:g} Hz)"}
    raise BearingSimError(f"{p} is neither a bag directory nor a bearing-sim simulate .npz")


def plot_recording(path: str | Path, out: str | Path, progress=None) -> Path:
    plt = plt_module()
    r = load_recording(path, progress)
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
    return save(fig, Path(out))
