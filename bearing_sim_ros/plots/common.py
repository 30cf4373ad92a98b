"""What the figures and plots share: matplotlib on demand, waveforms with N_LZ changes
and impacts marked, spectra with BPFO harmonics marked, the DAQ resampling of a chunk.

matplotlib is an optional extra (``pip install .[figures]``); nothing else needs it.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..daq.parameters import DaqParameters
from ..daq.virtual_daq import VirtualDaq
from ..errors import BearingSimError
from ..physics.output import Chunk
from ..physics.parameters import ModelParameters
from ..physics.simulator import Simulator


def plt_module():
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


def daq_signal(c: Chunk, rate: float, dt: float, sensor: bool = False) -> np.ndarray:
    """The housing channel of a chunk through the virtual DAQ (the sensor model on when
    ``sensor``)."""
    daq = VirtualDaq(DaqParameters(daq_rate=rate).with_updates({"sensor.enabled": sensor}), dt)
    return daq.process(c.housing_accel, c.shaft_accel, c.n_lz).housing_accel


def mark_harmonics(ax, bpfo: float, f_max: float) -> None:
    for k in range(1, int(f_max / bpfo) + 1):
        ax.axvline(k * bpfo, color="tab:orange", ls="--", lw=0.7, alpha=0.8)




def save(fig, path: Path) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    import matplotlib.pyplot as plt
    plt.close(fig)
    return path
