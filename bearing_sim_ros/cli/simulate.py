"""``bearing-sim simulate``: run the model offline and write every output to an .npz."""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from ..errors import BearingSimError
from .common import add_scenario_options, new_file, positive_seconds, scenario_of

#: simulated seconds per call of the simulator
CHUNK = 0.05


def add_parser(sub) -> None:
    p = sub.add_parser("simulate", help="run the model offline and write an .npz")
    add_scenario_options(p)
    p.add_argument("--duration", type=float, required=True, help="simulated seconds")
    p.add_argument("--out", required=True, help="output .npz file")
    p.add_argument("--force", action="store_true", help="overwrite --out if it exists")
    p.set_defaults(func=main)


def main(args: argparse.Namespace) -> int:
    from ..offline.npz import write_npz
    from ..physics.output import Chunk
    from ..physics.parameters import describe_faults
    from ..physics.simulator import Simulator

    params = scenario_of(args).model
    positive_seconds(args.duration)
    out = Path(args.out)
    if out.is_dir():
        raise BearingSimError(f"--out {out} is a directory; give a file name (.npz)")
    if out.suffix != ".npz":
        out = out.with_suffix(out.suffix + ".npz")
    new_file(out, args.force)
    n_total = int(round(args.duration / params.dt))
    if n_total < 1:
        raise BearingSimError(f"--duration {args.duration:g} s is shorter than one time step "
                              f"(dt = {params.dt:g} s)")
    sim = Simulator(params)
    chunk_steps = max(1, int(round(CHUNK / params.dt)))
    chunks, t0 = [], time.perf_counter()
    done = 0
    while done < n_total:
        n = min(chunk_steps, n_total - done)
        chunks.append(sim.step(n))
        done += n
    elapsed = time.perf_counter() - t0
    c = Chunk.concatenate(chunks)
    d = sim.derived
    write_npz(out, c, params, d)
    print(f"simulated {args.duration:g} s ({n_total} steps of {params.dt:g} s) in "
          f"{elapsed:.2f} s: {args.duration / elapsed:.1f}x real time")
    print(f"  speed {params.speed_rpm:g} rpm, load {params.radial_load:g} N, BPFO "
          f"{d.kin.bpfo:.2f} Hz, BPFI {d.kin.bpfi:.2f} Hz, 2 BSF {2 * d.kin.bsf:.2f} Hz, "
          f"faults: {describe_faults(params)}")
    print(f"  housing acceleration: rms {np.std(c.housing_accel):.4g} m/s^2, peak "
          f"{np.max(np.abs(c.housing_accel)):.4g} m/s^2; impacts {len(c.impacts)}; "
          f"N_LZ {int(c.n_lz.min())}..{int(c.n_lz.max())}")
    print(f"  wrote {out}")
    return 0
