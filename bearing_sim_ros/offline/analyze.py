"""``bearing-sim analyze BAG``: the monitor's analysis run over a recorded bag."""

from __future__ import annotations

from pathlib import Path
from typing import Callable

from ..config.settings import MonitorSettings
from ..errors import ParameterError, StreamError
from ..monitor.analysis import BlockAnalyzer, Report
from ..monitor.configure import analyzer_for
from .readback import BLOCK, INFO, iter_stream


def analyze_bag(bag: str | Path, window: float | None = None,
                band: tuple[float, float] | None = None,
                progress: Callable[[float], None] | None = None,
                settings: MonitorSettings | None = None
                ) -> tuple[Report, BlockAnalyzer, dict]:
    """Feed a bag's blocks and impacts, in file order, to a :class:`BlockAnalyzer` with the
    monitor's ``settings`` (levels, fault-type rules; None: the defaults)."""
    analyzer, info = None, {}
    pending: list = []
    for kind, stamp, payload in iter_stream(bag, progress=progress):
        if kind == INFO and not info:
            info = payload
            if band is not None and band[1] > info["sample_rate_hz"] / 2:
                raise ParameterError("--band", f"{band[0]:g} {band[1]:g}",
                                     f"a band below the Nyquist frequency "
                                     f"{info['sample_rate_hz'] / 2:g} Hz of this bag")
            analyzer = analyzer_for(info, settings, window=window or 1.0, band=band)
        elif kind != INFO:
            pending.append((kind, stamp, payload))
        if analyzer is not None:
            for k, s, rows in pending:
                if k == BLOCK:
                    analyzer.add_block(s, rows["housing_accel"], rows["n_lz"])
                else:
                    analyzer.add_impact(s)
            pending = []
    if analyzer is None:
        raise StreamError(f"{bag} has no /bearing_sim/stream_info: not a bearing_sim bag")
    if not analyzer.samples()[0].size:
        raise StreamError(f"{bag} holds no samples (a stream_info but no /bearing_sim/accel "
                          "block): nothing to analyse")
    return analyzer.report(), analyzer, info


def format_report(report: Report, analyzer: BlockAnalyzer) -> str:
    v = report.values
    level = ("OK", "WARN", "ERROR")[report.level]
    lines = [f"status {level}" + (": " + "; ".join(report.reasons) if report.reasons else ""),
             f"window {report.window_samples} samples at {analyzer.rate:g} Hz, BPFO "
             f"{analyzer.bpfo:.2f} Hz",
             f"rms {v['rms']:.4g} m/s^2, peak {v['peak']:.4g}, crest factor "
             f"{v['crest_factor']:.2f}, kurtosis {v['kurtosis']:.2f}",
             "spectrum at 1X..4X BPFO (m/s^2): " + "  ".join(
                 f"{v[f'bpfo_{k}x']:.4g}" for k in range(1, 5)),
             f"envelope ({v['band_low_hz']:.0f}-{v['band_high_hz']:.0f} Hz) at 1X..4X BPFO: "
             + "  ".join(f"{v[f'env_bpfo_{k}x']:.4g}" for k in range(1, 5)),
             (f"strongest line (envelope if computed) {v['dominant_hz']:.2f} Hz = "
              f"{v['dominant_hz'] / analyzer.bpfo:.3f} x BPFO" if analyzer.bpfo > 0 else
              "standstill: no ball passes, no BPFO lines"),
             (f"impulses: {int(v['impulses_defect'])} at defect impacts, "
              f"{int(v['impulses_load_zone'])} at load-zone changes (varying compliance), "
              f"{int(v['impulses_unexplained'])} unexplained" if analyzer.attributable else
              f"impulses: {int(v['impulses_unexplained'])} found (a recording has no impact "
              "or N_LZ channel: not attributed)"),
             _fault_lines(report),
             f"gaps in the input: {len(analyzer.gaps)}"
             + "".join(f"\n  at {g.at_ns} ns: {g.missing} samples missing" for g in analyzer.gaps)]
    return "\n".join(lines)


def _fault_lines(report: Report) -> str:
    """The fault type and the evidence of each candidate (envelope spectrum)."""
    d = report.diagnosis
    if d is None:
        return "fault type: not assessed (no envelope spectrum: standstill or rate too low)"
    out = [f"fault type: {d.fault.upper()}" + (
        f" (first line {d.score:.0f}x the envelope floor"
        + ("" if d.strong else ": weak evidence") + ")" if d.fault != "healthy" else "")]
    for fault, lines in d.evidence.items():
        out.append(f"  {fault:16s} " + ", ".join(ln.describe() for ln in lines))
    return "\n".join(out)
