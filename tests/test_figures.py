"""Figures of the paper and the plot command (matplotlib, headless)."""

import numpy as np
import pytest

from bearing_sim_ros.cli import main
from bearing_sim_ros.errors import BearingSimError
from bearing_sim_ros.plots.paper import make_all
from bearing_sim_ros.plots.recording import plot_recording


def test_all_figures_and_the_640hz_finding(tmp_path):
    paths, table = make_all(tmp_path)
    names = {p.name.split("_")[0] for p in paths}
    assert names == {"fig10", "fig11", "fig12", "fig13", "fig14", "fig15", "fig16", "fig17",
                     "fig18", "fig19", "fig22", "fig23", "fig24", "fig25", "fig26", "fig27",
                     "faults"}
    assert all(p.stat().st_size > 10_000 for p in paths)
    # Figs. 22-23, the paper's warning: at the 640 Hz sampling of the experiment the healthy
    # bearing already shows BPFO peaks of the same order as a 0.5 mm defect (within 2x)
    healthy, small = np.array(table["healthy"]), np.array(table["a_d = 0.5 mm"])
    assert np.all(healthy > 0) and np.all(small / healthy < 2.0)
    # and the peaks grow with the defect size at 1X (Figs. 23-26, Fig. 27a)
    one_x = [table[k][0] for k in ("a_d = 0.5 mm", "a_d = 1 mm", "a_d = 1.5 mm")]
    assert one_x == sorted(one_x)


def test_plot_npz_and_bag(tmp_path, capsys):
    npz, bag = tmp_path / "s.npz", tmp_path / "bag"
    assert main(["simulate", "--duration", "0.1", "--out", str(npz)]) == 0
    assert main(["record", "--duration", "0.1", "--out", str(bag)]) == 0
    for src in (npz, bag):
        out = tmp_path / f"{src.stem}.png"
        assert main(["plot", str(src), "--out", str(out)]) == 0
        assert out.stat().st_size > 10_000
    with pytest.raises(BearingSimError, match="neither a bag"):
        plot_recording(tmp_path / "nothing.txt", tmp_path / "x.png")
