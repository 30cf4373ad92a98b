"""The ``bearing-sim`` command: run the bearing model without ROS (one module per command).

    bearing-sim simulate --params config/default.yaml --duration 1.0 --out run.npz
    bearing-sim simulate --set radial_load=500 --set defect.angle_deg=1.9 --duration 0.5 \\
        --out run.npz
    bearing-sim record --params config/default.yaml --duration 10 [--out bags/NAME]
    bearing-sim run --params config/default.yaml --duration 5   # node + recorder (make run)
    bearing-sim bag reindex bags/NAME   # after a crash: repair, rebuild metadata.yaml
    bearing-sim figures --out docs/figures   # the paper's simulated figures
    bearing-sim plot bags/NAME --out run.png  # waveform, spectrum, envelope spectrum
    bearing-sim analyze bags/NAME [--plot run.png]   # condition-monitoring indicators
    bearing-sim export bags/NAME --format parquet --out run.parquet   # csv, wav, hdf5 too
    bearing-sim params            # every parameter with unit, range and source
    bearing-sim warmup            # compile the numba kernels into their cache

Exit status: 0 done, 1 a failure while running, 2 bad input (errors.py).
"""

from __future__ import annotations

import argparse
import os
import sys
from typing import Sequence

from ..errors import EXIT_FAILURE, EXIT_OK, BearingSimError
from . import analyze, bag, dataset, export, figures, params, plot, record, run, simulate, warmup

#: the commands, in the order of --help
COMMANDS = (simulate, run, record, bag, export, dataset, figures, plot, analyze, warmup,
            params)

__all__ = ["COMMANDS", "build_parser", "main"]


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="bearing-sim", description=__doc__.split("\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)
    for command in COMMANDS:
        command.add_parser(sub)
    return parser


def main(args: Sequence[str] | None = None) -> int:
    """Run one command; a user sees a message and an exit status, never a traceback
    (BEARING_SIM_DEBUG=1 shows it for an internal error)."""
    parser = build_parser()
    ns = parser.parse_args(args)
    try:
        return ns.func(ns)
    except BearingSimError as e:
        print(f"bearing-sim: error: {e}", file=sys.stderr)
        return e.exit_status
    except KeyboardInterrupt:
        print("bearing-sim: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # `bearing-sim params | head`
        sys.stderr.close()
        return EXIT_OK
    except OSError as e:
        print(f"bearing-sim: error: {e.filename or ''}: {e.strerror or e}", file=sys.stderr)
        return EXIT_FAILURE
    except Exception as e:  # noqa: BLE001 - the promise above, with a way to see more
        if os.environ.get("BEARING_SIM_DEBUG"):
            raise
        print(f"bearing-sim: internal error: {type(e).__name__}: {e} (a bug: please report "
              "it; BEARING_SIM_DEBUG=1 shows the traceback)", file=sys.stderr)
        return EXIT_FAILURE


if __name__ == "__main__":
    sys.exit(main())
