"""The ``bearing-sim simulate`` file: every output of the simulator at its rate 1/dt.

One place for the format (README, "Offline simulation"): :func:`write_npz` writes it,
:func:`read_npz` reads it back (``bearing-sim plot``).
"""

from __future__ import annotations

import errno
import json
import os
from pathlib import Path

import numpy as np

from ..errors import StreamError, WriteError
from ..physics.derived import DerivedConstants
from ..physics.output import Chunk
from ..physics.parameters import ModelParameters, from_flat

#: per-step arrays and their Chunk attribute, in file order
STEP_KEYS = (("t", "t"), ("housing_accel", "housing_accel"), ("shaft_accel", "shaft_accel"),
             ("housing_disp", "housing_disp"), ("shaft_disp", "shaft_disp"),
             ("housing_vel", "housing_vel"), ("shaft_vel", "shaft_vel"), ("n_lz", "n_lz"),
             ("cage_angle", "cage_angle"), ("squeeze_damping", "squeeze_damping"))
#: impact arrays and their ImpactEvents attribute
IMPACT_KEYS = (("impact_t", "t"), ("impact_ball", "ball"), ("impact_force", "force"),
               ("impact_x_cmax", "x_cmax"), ("impact_velocity", "velocity"),
               ("impact_duration", "duration"))


def write_npz(path: Path, chunk: Chunk, params: ModelParameters,
              derived: DerivedConstants) -> None:
    arrays = {key: getattr(chunk, attr) for key, attr in STEP_KEYS}
    arrays.update({key: getattr(chunk.impacts, attr) for key, attr in IMPACT_KEYS})
    arrays.update(params=np.array(json.dumps(params.to_flat(), sort_keys=True)),
                  bpfo=np.array(derived.kin.bpfo), dt=np.array(params.dt))
    # written beside it and renamed: a failure (a full disk) leaves no partial file, and an
    # existing file replaced with --force stays whole until the new one is complete
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        with open(tmp, "wb") as fh:
            np.savez(fh, **arrays)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except OSError as e:
        tmp.unlink(missing_ok=True)
        what = "the disk is full" if e.errno == errno.ENOSPC else e.strerror
        raise WriteError(f"cannot write {path}: {what}; nothing was written"
                         + (" (the existing file is unchanged)" if path.exists() else "")) from None


def read_npz(path: Path) -> tuple[dict[str, np.ndarray], ModelParameters]:
    """The arrays of a simulate file and its parameters."""
    try:
        with np.load(path) as z:
            arrays = {k: z[k] for k in z.files}
    except (OSError, ValueError) as e:
        raise StreamError(f"{path} is not a bearing-sim simulate .npz: {e}") from None
    missing = [k for k in ("params", "dt", "housing_accel", "n_lz") if k not in arrays]
    if missing:
        raise StreamError(f"{path} is not a bearing-sim simulate .npz (no {', '.join(missing)})")
    return arrays, from_flat(json.loads(str(arrays["params"])))
