"""``bearing-sim warmup``: compile every numba kernel into its on-disk cache."""

from __future__ import annotations

import argparse
import time


def add_parser(sub) -> None:
    p = sub.add_parser("warmup", help="compile the numba kernels into their cache")
    p.set_defaults(func=main)


def main(args: argparse.Namespace) -> int:
    from ..daq.parameters import DaqParameters
    from ..daq.virtual_daq import VirtualDaq
    from ..physics.parameters import ModelParameters
    from ..physics.simulator import METHODS, Simulator

    t0 = time.perf_counter()
    for method in METHODS:
        for record in ("all", "accel"):
            c = Simulator(ModelParameters(), method=method, record=record).advance(0.0015)
    VirtualDaq(DaqParameters(daq_rate=51200.0), 5e-7).process(
        c.housing_accel, c.shaft_accel, c.n_lz)
    print(f"numba kernels compiled and cached in {time.perf_counter() - t0:.1f} s")
    return 0
