"""Golden outputs of every config/ scenario, produced through the `bearing-sim` command.

    .venv/bin/python tests/golden/golden.py write DIR [--full]
    .venv/bin/python tests/golden/golden.py compare DIR_A DIR_B [--exact]

`write` runs every scenario of config/ through `simulate` (the internal rate 1/dt) and
`record` at 51.2 kHz and 2 MHz, decodes the bags with the mcap reader and a CDR decoder of
its own (no project code), and stores the arrays. Without --full they are shortened and
strided for the committed reference of tests/golden/test_golden.py; with --full they are
whole (the bit-for-bit proof of a restructuring, kept outside the repository).
Only the command line is used, so the same script runs against any version of the package.
"""

from __future__ import annotations

import argparse
import json
import struct
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
SIM_KEYS = ("housing_accel", "shaft_accel", "n_lz", "impact_t", "impact_ball", "impact_force",
            "impact_x_cmax", "impact_velocity", "impact_duration")


def scenarios() -> list[Path]:
    return sorted((ROOT / "config").glob("*.yaml"))


def _cli(argv: list[str]) -> None:
    from bearing_sim_ros.cli import main
    code = main(argv)
    if code:
        raise SystemExit(f"bearing-sim {' '.join(argv)} exited {code}")


def _pointcloud2(data: bytes) -> tuple[int, np.ndarray]:
    """(stamp ns, rows) of a CDR PointCloud2, decoded here from the wire format."""
    off = 4

    def align(n):
        nonlocal off
        off += (-(off - 4)) % n

    def u32():
        nonlocal off
        align(4)
        v = struct.unpack_from("<I", data, off)[0]
        off += 4
        return v

    def string():
        nonlocal off
        n = u32()
        s = data[off:off + n - 1].decode()
        off += n
        return s

    sec = struct.unpack_from("<i", data, off)[0]
    off += 4
    nsec = u32()
    string()
    u32()
    width = u32()
    names, offsets, formats = [], [], []
    codes = {2: "u1", 7: "<f4", 8: "<f8", 1: "i1", 4: "<u2", 6: "<u4"}
    for _ in range(u32()):
        names.append(string())
        offsets.append(u32())
        formats.append(codes[data[off]])
        off += 1
        u32()
    off += 1
    step = u32()
    u32()
    n = u32()
    payload = data[off:off + n]
    dt = np.dtype({"names": names, "offsets": offsets, "formats": formats, "itemsize": step})
    return sec * 1_000_000_000 + nsec, np.frombuffer(payload, dtype=dt, count=width)


def read_bag(bag: Path) -> dict[str, np.ndarray]:
    from mcap.reader import make_reader

    out: dict[str, list] = {"stamps": [], "widths": [], "housing_accel": [], "shaft_accel": [],
                            "n_lz": [], "clipped": [], "impact_stamps": [], "impact_rows": []}
    info = None
    for f in sorted(bag.glob("*.mcap")):
        with open(f, "rb") as fh:
            for _, ch, msg in make_reader(fh).iter_messages():
                if ch.topic.endswith("/accel"):
                    stamp, rows = _pointcloud2(msg.data)
                    out["stamps"].append(stamp)
                    out["widths"].append(len(rows))
                    for k in ("housing_accel", "shaft_accel", "n_lz", "clipped"):
                        out[k].append(np.array(rows[k]))
                elif ch.topic.endswith("/impacts"):
                    stamp, rows = _pointcloud2(msg.data)
                    out["impact_stamps"].append(stamp)
                    out["impact_rows"].append([float(rows[k][0]) for k in rows.dtype.names])
                elif ch.topic.endswith("/stream_info") and info is None:
                    n = struct.unpack_from("<I", msg.data, 4)[0]
                    info = json.loads(msg.data[8:8 + n - 1].decode())
    arrays = {k: np.concatenate(out[k]) for k in ("housing_accel", "shaft_accel", "n_lz",
                                                   "clipped")}
    arrays["stamps"] = np.array(out["stamps"], dtype=np.int64)
    arrays["widths"] = np.array(out["widths"], dtype=np.int64)
    arrays["impact_stamps"] = np.array(out["impact_stamps"], dtype=np.int64)
    arrays["impact_rows"] = np.array(out["impact_rows"], dtype=np.float64).reshape(-1, 5)
    arrays["rate"] = np.array(info["sample_rate_hz"])
    return arrays


#: (simulate s, record 51.2 kHz s, record 2 MHz s, stride of float channels) per mode
DURATIONS = {"full": (0.1, 0.5, 0.2, 1), "short": (0.04, 0.04, 0.02, 1)}
SIM_STRIDE = {"full": 1, "short": 64}
REC_STRIDE = {"full": 1, "short": 16}


def write(out: Path, mode: str) -> None:
    out.mkdir(parents=True, exist_ok=True)
    t_sim, t_51, t_2m, _ = DURATIONS[mode]
    with tempfile.TemporaryDirectory() as tmp:
        for cfg in scenarios():
            name = cfg.stem
            npz = Path(tmp) / f"{name}.npz"
            _cli(["simulate", "--params", str(cfg), "--duration", str(t_sim), "--out", str(npz)])
            data: dict[str, np.ndarray] = {}
            with np.load(npz) as z:
                p = json.loads(str(z["params"]))
                data["static_accel"] = np.array(p["radial_load"] / p["structure.shaft_mass"])
                for k in SIM_KEYS:
                    a = z[k]
                    if k in ("housing_accel", "shaft_accel"):
                        a = a[::SIM_STRIDE[mode]]
                    data[f"sim_{k}"] = a
            for tag, rate, dur in (("r51k", 51200, t_51), ("r2m", 2000000, t_2m)):
                bag = Path(tmp) / f"{name}_{tag}"
                _cli(["record", "--params", str(cfg), "--duration", str(dur), "--set",
                      f"daq_rate={rate}", "--out", str(bag)])
                for k, a in read_bag(bag).items():
                    if k in ("housing_accel", "shaft_accel") and tag == "r2m":
                        a = a[::REC_STRIDE[mode]]
                    data[f"{tag}_{k}"] = a
            np.savez_compressed(out / f"{name}.npz", **data)
            print(f"  {name}: {sum(a.size for a in data.values())} values", flush=True)


def compare_arrays(name: str, key: str, a: np.ndarray, b: np.ndarray, exact: bool,
                   scale: float = 0.0) -> list[str]:
    """Differences of one array, or [] when it matches (exactly, or to the tolerance of
    tests/golden/test_golden.py: float channels within 1e-11 of (their peak + ``scale``),
    plus one float32 unit in the last place for float32 payloads; counts equal but within
    one sample of a change). ``scale`` is the acceleration of the static load on the
    shaft, F_r / m_s: an acceleration is the small difference of forces that large, so
    their rounding sets the size of a last-bit difference."""
    if a.shape != b.shape:
        return [f"{name}/{key}: shape {a.shape} != {b.shape}"]
    if exact or a.dtype.kind in "iub" and not key.endswith("n_lz"):
        if not np.array_equal(a, b):
            bad = int(np.count_nonzero(a != b))
            return [f"{name}/{key}: {bad} of {a.size} values differ"]
        return []
    if key.endswith("n_lz"):
        changes = np.flatnonzero(np.diff(a.astype(int)))
        for i in np.flatnonzero(a != b):
            if changes.size == 0 or np.min(np.abs(changes - i)) > 1:
                return [f"{name}/{key}: differs at {i}, away from a change"]
        return []
    a64, b64 = a.astype(np.float64), b.astype(np.float64)
    peak = float(np.max(np.abs(a64))) if a64.size else 0.0
    tol = 1e-11 * (peak + (scale if key.endswith("accel") else 0.0))
    if a.dtype == np.float32:
        tol = tol + np.spacing(np.abs(a)).astype(np.float64)
    err = np.abs(a64 - b64)
    if np.any(err > tol):
        i = int(np.argmax(err - tol))  # a flat index: the arrays may be 2-D
        return [f"{name}/{key}: |diff| {err.flat[i]:.3g} at {i} above tolerance "
                f"(peak {peak:.3g})"]
    return []


def compare(a_dir: Path, b_dir: Path, exact: bool) -> list[str]:
    problems = []
    names_a = sorted(p.name for p in a_dir.glob("*.npz"))
    names_b = sorted(p.name for p in b_dir.glob("*.npz"))
    if names_a != names_b:
        problems.append(f"scenario files differ: {names_a} vs {names_b}")
    for n in sorted(set(names_a) & set(names_b)):
        with np.load(a_dir / n) as za, np.load(b_dir / n) as zb:
            if sorted(za.files) != sorted(zb.files):
                problems.append(f"{n}: keys differ")
                continue
            scale = float(za["static_accel"]) if "static_accel" in za.files else 0.0
            for k in za.files:
                problems += compare_arrays(n, k, za[k], zb[k], exact, scale)
    return problems


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    w = sub.add_parser("write")
    w.add_argument("out", type=Path)
    w.add_argument("--full", action="store_true")
    c = sub.add_parser("compare")
    c.add_argument("a", type=Path)
    c.add_argument("b", type=Path)
    c.add_argument("--exact", action="store_true")
    args = ap.parse_args()
    if args.cmd == "write":
        write(args.out, "full" if args.full else "short")
        return 0
    problems = compare(args.a, args.b, args.exact)
    print("\n".join(problems) if problems else "identical" if args.exact else "within tolerance")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
