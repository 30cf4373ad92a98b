"""Print the paper's numbers next to this model's, for docs/validation.md.

    .venv/bin/python benchmarks/paper_numbers.py
"""

from __future__ import annotations

import numpy as np

from bearing_sim_ros.physics.derived import derive
from bearing_sim_ros.physics.load import distribute, n_lz_switches
from bearing_sim_ros.physics.parameters import ModelParameters
from bearing_sim_ros.physics.simulator import Simulator


def peak(params: ModelParameters, settle: float = 0.05, span: float = 0.1) -> float:
    sim = Simulator(params, record="accel")
    sim.advance(settle)
    return float(np.abs(sim.advance(span).housing_accel).max())


def rel_rms(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.sqrt(np.mean((a - b) ** 2)) / np.std(a))


def rise_fall(params: ModelParameters) -> float:
    """Mean peak |a_h| within 1 ms after N_LZ rises over that after it falls."""
    sim = Simulator(params)
    sim.advance(0.05)
    c = sim.advance(0.03)
    d = np.diff(c.n_lz.astype(int))
    win = int(1e-3 / params.dt)

    def pk(i):
        return np.abs(c.housing_accel[i:i + win]).max()

    return float(np.mean([pk(i) for i in np.flatnonzero(d > 0)])
                 / np.mean([pk(i) for i in np.flatnonzero(d < 0)]))


def convergence() -> None:
    """Linear-map path against the direct solve and against halving dt (40 ms, 1500 rpm)."""
    for label, p in (("healthy", ModelParameters().with_updates({"defect.enabled": False})),
                     ("defect", ModelParameters())):
        a = Simulator(p).advance(0.04)
        d = Simulator(p, method="direct").advance(0.04)
        h = Simulator(p.with_updates({"dt": p.dt / 2})).advance(0.04)
        print(f"== convergence, {label}: linear map vs direct "
              f"{rel_rms(d.housing_accel, a.housing_accel):.2g}; halving dt "
              f"{rel_rms(h.housing_accel[::2], a.housing_accel):.2g} (rel. RMS of a_h)")


def film_free_fit() -> None:
    """The K_n of Fig. 10c's 1 -> 2 switch at 0.29638 rad without a film in Eq. 21."""
    import math
    from dataclasses import replace

    from bearing_sim_ros.physics.load import fit_load_deflection_constant

    base = ModelParameters().with_updates({"defect.enabled": False})

    def derived_for(kn):
        d = derive(base.with_updates({"contact.load_deflection_constant": kn}))
        return replace(d, bearing=d.bearing._replace(offset=base.bearing.clearance / 2))

    def with_film(kn):
        return derive(base.with_updates({"contact.load_deflection_constant": kn}))

    # bracket where the first switch is 1 -> 2 (below ~5e10 it is a 3 -> 2 switch)
    kn = fit_load_deflection_constant(derived_for, 0.29638, bracket=(5e10, 1e12))
    kf = fit_load_deflection_constant(with_film, 0.29638, bracket=(5e10, 1e12))
    print(f"== Fig. 10c fit without a film: K_n {kn:.4g} N/m^1.5 (with the film: {kf:.4g}); "
          f"the 2 -> 1 switch is phi_s - 0.29638 = {2 * math.pi / 7 - 0.29638:.4f} rad")


def formulations() -> None:
    """Healthy peaks against load (Fig. 12) and speed (Fig. 13), rise/fall, per formulation."""
    for form in ("rig", "grounded", "paper"):
        for cal in ("paper", "hertz"):
            base = ModelParameters(formulation=form).with_updates(
                {"contact.calibration": cal, "defect.enabled": False,
                 "bearing.ball_mass": 0.0027})
            loads = [peak(base.with_updates({"radial_load": f}), 0.1, 0.031)
                     for f in (100.0, 500.0, 1000.0)]
            speeds = [peak(base.with_updates({"radial_load": 1000.0, "speed_rpm": n}), 0.1,
                           2 / derive(base.with_updates({"speed_rpm": n})).kin.bpfo)
                      for n in (500.0, 1000.0, 1500.0, 2000.0)]
            rf = [rise_fall(base.with_updates({"radial_load": f})) for f in (100.0, 500.0, 1000.0)]
            print(f"== {form}, {cal} constants: Fig. 12 peaks 100/500/1000 N "
                  + " / ".join(f"{v:.3g}" for v in loads) + "; Fig. 13 500-2000 rpm "
                  + " / ".join(f"{v:.3g}" for v in speeds) + "; rise/fall "
                  + " / ".join(f"{v:.2f}" for v in rf))


def main() -> None:
    base = ModelParameters()
    convergence()
    film_free_fit()
    formulations()
    for cal in ("hertz", "paper"):
        p = base.with_updates({"contact.calibration": cal})
        m = derive(p)
        print(f"== calibration '{cal}': K_n ball {m.kn:.4g}, in defect {m.kn_defect:.4g}, "
              f"edge {m.kn_edge:.4g} N/m^1.5; film {m.film * 1e6:.3f} um at {m.film_load:.1f} N")
        print(f"   raceway constants: inner {m.kn_inner:.4g}, outer {m.kn_outer:.4g}, "
              f"edge (Hertz) {m.kn_edge_hertz:.4g} N/m^1.5")
        healthy = p.with_updates({"defect.enabled": False})
        sw = n_lz_switches(derive(healthy))
        print("   Fig. 10c N_LZ switches (100 N): " + ", ".join(
            f"{a} -> {b} at {psi:.5f} rad" for psi, a, b in sw) +
            f"; psi_LZ at psi=0.3: {distribute(derive(healthy), 0.3).half_angle:.4f} rad")
        imp = derive(p.with_updates({"radial_load": 1000.0})).outer_race.impact
        print(f"   Fig. 14 (1000 N): F_co {imp.contact_force:.1f} N, v0 {imp.velocity:.4f} m/s, "
              f"x_cmax {imp.x_cmax * 1e6:.3f} um, F_imp {imp.force:.1f} N, "
              f"pulse {imp.duration * 1e6:.1f} us")
        imp100 = m.outer_race.impact
        print(f"   impact at 100 N: F_co {imp100.contact_force:.1f} N, v0 {imp100.velocity:.4f} "
              f"m/s, x_cmax {imp100.x_cmax * 1e6:.3f} um, F_imp {imp100.force:.1f} N")
        sim = Simulator(p)
        c = sim.advance(0.06)
        rises = c.t[1:][np.diff(c.n_lz.astype(int)) > 0]
        g = sim.derived.outer_race.geometry
        entry = (sim.derived.outer_race.center - g.theta_d / 2 + 3 * sim.derived.spacing) \
            / sim.derived.kin.cage_speed
        late = rises[rises > 0.045]
        print(f"   Fig. 16: N_LZ rises at {', '.join(f'{t:.4f}' for t in late)} s;"
              f" entry {entry:.4f} s; impacts {', '.join(f'{t:.4f}' for t in c.impacts.t)} s")
        loads = {f: peak(healthy.with_updates({"radial_load": f})) for f in (100.0, 500.0, 1000.0)}
        print("   Fig. 12 healthy peak |a_h| (m/s^2): " +
              ", ".join(f"{f:g} N: {v:.3f}" for f, v in loads.items()))
        speeds = {n: peak(healthy.with_updates({"radial_load": 1000.0, "speed_rpm": n}), 0.1, 0.2)
                  for n in (500.0, 1000.0, 1500.0, 2000.0)}
        print("   Fig. 13 healthy peak |a_h| at 1000 N (m/s^2): " +
              ", ".join(f"{n:g} rpm: {v:.3f}" for n, v in speeds.items()))
        defect = {a: peak(p.with_updates({"defect.angle_deg": a}), 0.02)
                  for a in (30.0, 1.9)}
        print("   Figs. 16/19 defective peak |a_h| at 100 N (m/s^2): " +
              ", ".join(f"{a:g} deg: {v:.1f}" for a, v in defect.items()))


if __name__ == "__main__":
    main()
