"""Real-time factor of the physics core, and a plain scipy solve_ivp baseline.

    .venv/bin/python benchmarks/bench_physics.py [--seconds 5] [--baseline-ms 5]

Prints, for the default defective case (Table 1/2, 1500 rpm, 100 N, dt = 5e-7 s):
- the table path in node-sized chunks (50 ms), recording accelerations only and all outputs;
- the direct path (Eq. 22 solved at every RK4 stage);
- a straightforward scipy implementation of the same equations (solve_ivp, RK45, the
  quasi-static solve with scipy.optimize.brentq inside the right-hand side), over a short
  span, and the speed ratio against it. All figures come from this one run.
"""

from __future__ import annotations

import argparse
import math
import os
import platform
import time

import numpy as np
from scipy import integrate, optimize

from bearing_sim_ros.physics.parameters import ModelParameters
from bearing_sim_ros.physics.simulator import Simulator


def real_time_factor(sim: Simulator, seconds: float, chunk: float) -> float:
    n_chunks = max(1, int(round(seconds / chunk)))
    sim.advance(chunk)  # warm-up (numba cache load, first allocation)
    t0 = time.perf_counter()
    for _ in range(n_chunks):
        sim.advance(chunk)
    return n_chunks * chunk / (time.perf_counter() - t0)


def kernel_ns_per_step(params: ModelParameters, steps: int = 1_000_000) -> tuple[float, float]:
    """ns per step of the map loop and of the explicit RK4 loop on the same table, kernels
    only (no Python, no allocation), interleaved three times; the best of each."""
    from bearing_sim_ros.physics.kernels import integrate_map, integrate_table

    sim = Simulator(params, record="accel")
    m, (table, n_grid, mp, n_map) = sim.model, sim._table
    z = np.zeros(0)
    a_s, a_h, nlz = np.empty(steps), np.empty(steps), np.empty(steps, dtype=np.int8)
    best = {"map": math.inf, "explicit": math.inf}
    for _ in range(3):
        for name in best:
            state = sim._state.copy()
            t0 = time.perf_counter()
            if name == "map":
                integrate_map(state, 0, steps, params.dt, 0, 0.0, m.kin.cage_speed, m.structure,
                              m.constants, table, n_grid, mp, n_map, z, z, z, False,
                              z, z, z, z, a_s, a_h, nlz, z)
            else:
                integrate_table(state, 0, steps, params.dt, 0, 0.0, m.kin.cage_speed,
                                m.structure, m.constants, table, n_grid, z, z, z, False,
                                z, z, z, z, a_s, a_h, nlz, z)
            best[name] = min(best[name], (time.perf_counter() - t0) / steps * 1e9)
    return best["map"], best["explicit"]


def scipy_baseline(params: ModelParameters, span: float) -> tuple[float, int]:
    """The same model written the obvious way: returns (real-time factor, RHS calls)."""
    sim = Simulator(params)  # only for its derived constants and the initial state
    m, k, st = sim.model, sim.model.constants, sim.model.structure
    w = m.kin.cage_speed
    imp = m.impact
    alpha = m.defect_center
    calls = [0]

    def sink(rel: float) -> float:
        half = k.theta_d / 2
        if not (0 <= rel < k.theta_d) or k.sink_st <= 0:
            return 0.0
        theta = half * math.sinh(k.sink_st * rel / half) / math.sinh(k.sink_st) \
            if rel < half else k.theta_d - rel
        sb = min(1.0, k.sink_ratio * math.sin(theta))
        return k.sink_radius * (1 - math.sqrt(1 - sb * sb))

    def quasi_static(psi: float):
        ang = psi + np.arange(k.n_balls) * k.spacing
        c = np.cos(ang)
        rel = (ang - k.defect_entry) % (2 * math.pi)
        inside = rel < k.theta_d
        off = k.offset + np.array([sink(r) for r in rel])
        kn = np.where(inside, k.kn_defect, k.kn)

        def g(x):
            d = np.clip(x * c - off, 0, None)
            return np.sum(np.where(c > 0, kn * d ** 1.5 * c, 0.0)) - k.radial_load

        x = optimize.brentq(g, np.min(off[c > 0] / c[c > 0]), 1e-3, xtol=1e-16)
        d = np.clip(x * c - off, 0, None)
        loaded = (c > 0) & (d > 0)
        f = kn * d ** 1.5
        kb = np.sum(np.where(loaded, 1.5 * kn * np.sqrt(d) * c * c, 0.0))
        ce = np.sum(np.where(loaded, k.damping_coef * f ** k.damping_exp * c * c, 0.0))
        return x, kb, ce

    def impact_force(t: float) -> float:
        j = math.floor((w * t - alpha) / k.spacing)
        t0 = (alpha + j * k.spacing) / w
        if 0 <= t - t0 <= imp.duration:
            return imp.force * m.impact_projection * math.sin(math.pi * (t - t0) / imp.duration)
        return 0.0

    def rhs(t, y):
        calls[0] += 1
        xs, vs, xh, vh = y
        xq, kb, ce = quasi_static(w * t)
        f = st.fr + kb * ((xs - xh) - xq)
        a_s = (-st.cs * vs - ce * (vs - vh) - st.ks * xs - f) * st.inv_ms
        a_h = (-st.ch * vh + ce * (vs - vh) + f - st.fr + impact_force(t)) * st.inv_mh
        return [vs, a_s, vh, a_h]

    t0 = time.perf_counter()
    integrate.solve_ivp(rhs, (0.0, span), sim.state, method="RK45", rtol=1e-8, atol=1e-15,
                        max_step=params.dt * 20)
    return span / (time.perf_counter() - t0), calls[0]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seconds", type=float, default=5.0, help="signal per table measurement")
    ap.add_argument("--baseline-ms", type=float, default=5.0, help="span of the scipy baseline")
    a = ap.parse_args()
    params = ModelParameters()
    print(f"# bench_physics  {time.strftime('%Y-%m-%d %H:%M')}  {platform.processor() or platform.machine()}"
          f"  cores={os.cpu_count()}  python {platform.python_version()}")
    t0 = time.perf_counter()
    Simulator(params)
    print(f"start-up (derive + table, numba cache warm): {time.perf_counter() - t0:.3f} s")
    rtf_accel = real_time_factor(Simulator(params, record="accel"), a.seconds, 0.05)
    rtf_all = real_time_factor(Simulator(params), a.seconds, 0.05)
    rtf_direct = real_time_factor(Simulator(params, method="direct"), 0.2, 0.05)
    rtf_ivp, calls = scipy_baseline(params, a.baseline_ms * 1e-3)
    ns_map, ns_explicit = kernel_ns_per_step(params)
    print(f"table path, 50 ms chunks, accelerations only : {rtf_accel:8.2f} x real time "
          f"({1e9 / (rtf_accel * 2e6):.1f} ns/step)")
    print(f"table path, 50 ms chunks, all outputs        : {rtf_all:8.2f} x real time")
    print(f"direct path (Eq. 22 at every RK4 stage)      : {rtf_direct:8.2f} x real time")
    print(f"kernels alone: map {ns_map:.1f} ns/step ({500 / ns_map:.1f}x), explicit RK4 on the "
          f"same table {ns_explicit:.1f} ns/step ({500 / ns_explicit:.1f}x): "
          f"map {ns_explicit / ns_map:.2f}x faster")
    print(f"scipy solve_ivp RK45 baseline ({a.baseline_ms:g} ms, {calls} RHS calls): "
          f"{rtf_ivp:.5f} x real time")
    print(f"ratio table/baseline: {rtf_accel / rtf_ivp:,.0f}x   direct/baseline: "
          f"{rtf_direct / rtf_ivp:,.0f}x")


if __name__ == "__main__":
    main()
