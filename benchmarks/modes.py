"""Natural frequencies of each load path and where the simulated ringing sits.

    .venv/bin/python benchmarks/modes.py

For every formulation at 100, 500 and 1000 N (Table 1/2, 1500 rpm, defect at 30 deg): the
two undamped modes of the linearised structure (physics/modes.py) and the spectral peak of
0.2 s of the simulated housing and shaft accelerations at 1/dt, 5 Hz bins.
"""

from __future__ import annotations

import numpy as np

from bearing_sim_ros.monitor.analysis import amplitude_spectrum, dominant_line
from bearing_sim_ros.physics.derived import derive
from bearing_sim_ros.physics.modes import natural_frequencies
from bearing_sim_ros.physics.parameters import FORMULATIONS, ModelParameters
from bearing_sim_ros.physics.simulator import Simulator


def peak(x: np.ndarray, dt: float, lo: float, hi: float) -> float:
    return dominant_line(*amplitude_spectrum(x, 1.0 / dt), hi, lo)


def main() -> None:
    print("| formulation | F_r (N) | modes (Hz) | housing peak (Hz) | shaft peak (Hz) |")
    print("|---|---|---|---|---|")
    for form in FORMULATIONS:
        for load in (100.0, 500.0, 1000.0):
            p = ModelParameters(formulation=form, radial_load=load)
            f1, f2 = natural_frequencies(derive(p))
            sim = Simulator(p, record="accel")
            sim.advance(0.02)
            c = sim.advance(0.2)
            h = peak(c.housing_accel, p.dt, 300.0, 30000.0)
            s = peak(c.shaft_accel, p.dt, 3000.0, 10000.0)
            print(f"| {form} | {load:g} | {f1:.0f}, {f2:.0f} | {h:.0f} | {s:.0f} |")


if __name__ == "__main__":
    main()
