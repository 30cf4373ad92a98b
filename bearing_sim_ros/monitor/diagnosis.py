"""Which fault: the envelope spectrum read at each fault type's lines and sidebands.

The classic reading of an envelope spectrum (Randall & Antoni, MSSP 25 (2011) 485-520,
Sec. 3): an outer-race defect gives lines at BPFO and its harmonics; an inner-race defect
lines at BPFI with sidebands at the shaft frequency (the load zone modulates it once per
revolution); a rolling-element defect lines at 2 x BSF (and BSF) with sidebands at, and a
line at, the cage frequency FTF. Each candidate line is searched within +-SEARCH of its
kinematic frequency (slip moves it by 1-2 %) and measured against the envelope spectrum's
floor (its median over the fault-frequency range). A fault type is named when its first
line stands LINE times above the floor (LINE_OUTER for the outer race, whose BPFO a healthy
bearing's varying compliance also excites), modulates the envelope by at least DEPTH of its
mean, and one of its confirming lines (a harmonic or a sideband) stands CONFIRM times above
the floor; of several, the strongest first line wins. Otherwise: healthy. Below STRONG
times the floor the call is reported as weak evidence.

These are the default :class:`Rules` (set on the paper's bearings, docs/monitor.md). A
machine's own rules are set from simulated datasets of that machine
(``benchmarks/monitor_rules.py``: config/monitor/cwru_6205.yaml for the CWRU rig) and given
to the monitor node and ``bearing-sim analyze`` as the monitor's parameters
(config/settings.MonitorSettings: line_outer, line_inner, line_ball, confirm, strong_*).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

#: the fault types in the order of their codes (indicator ``fault_type``)
FAULT_TYPES = ("healthy", "outer race", "inner race", "rolling element")
#: first line / floor needed to name a fault
LINE = 6.0
#: ... for the outer race: a healthy bearing's varying compliance (the N_LZ switches, the
#: paper's Sec. 4) puts lines at BPFO itself, up to 60x the floor in this model's healthy
#: bearings at 100-1000 N (a localized outer-race defect: 150-500x); docs/monitor.md
LINE_OUTER = 100.0
#: confirming line (harmonic or sideband) / floor
CONFIRM = 3.0
#: first line / mean of the envelope: the modulation a fault makes (2 %)
DEPTH = 0.02
#: half width of the search about a kinematic frequency, relative (slip), plus one bin
SEARCH = 0.015
#: a named fault whose first line is below this many times the floor is reported as weak
#: evidence (the CWRU 0.007 in ball record reaches 12x at BPFI, its own lines 3-13x; the
#: rig's outer- and inner-race records 190-300x)
STRONG = 30.0


@dataclass(frozen=True)
class Rules:
    """The decision rules of :func:`diagnose` (the names are the monitor's parameters,
    config/settings.MonitorSettings): per fault type the first line's ratio to the floor
    that names it (``line_*``) and the ratio from which the call is strong evidence
    (``strong_*``); the confirming line's ratio; the modulation depth. The defaults are the
    module's constants."""

    line_outer: float = LINE_OUTER
    line_inner: float = LINE
    line_ball: float = LINE
    confirm: float = CONFIRM
    strong_outer: float = STRONG
    strong_inner: float = STRONG
    strong_ball: float = STRONG
    depth: float = DEPTH

    @property
    def lines(self) -> tuple[float, float, float]:
        """The naming thresholds in FAULT_TYPES[1:] order."""
        return (self.line_outer, self.line_inner, self.line_ball)

    @property
    def strongs(self) -> tuple[float, float, float]:
        """The strong-evidence thresholds in FAULT_TYPES[1:] order."""
        return (self.strong_outer, self.strong_inner, self.strong_ball)

    def line_of(self, fault: str) -> float:
        return self.lines[FAULT_TYPES.index(fault) - 1]

    def strong_of(self, fault: str) -> float:
        return self.strongs[FAULT_TYPES.index(fault) - 1]


#: the rules of the constants above
DEFAULT_RULES = Rules()


@dataclass(frozen=True)
class FaultFrequencies:
    """The kinematic frequencies of a bearing (Hz): physics/kinematics.py."""

    shaft: float
    ftf: float
    bpfo: float
    bpfi: float
    bsf: float

    @staticmethod
    def of(kin) -> "FaultFrequencies":
        return FaultFrequencies(kin.shaft_hz, kin.ftf, kin.bpfo, kin.bpfi, kin.bsf)


@dataclass(frozen=True)
class Line:
    """One line looked for: its name, where it should be, where the peak is, how strong."""

    name: str
    expected_hz: float
    found_hz: float
    amplitude: float
    ratio: float        # amplitude / floor

    def describe(self) -> str:
        return f"{self.name} {self.found_hz:.1f} Hz {self.ratio:.0f}x floor"


@dataclass
class Diagnosis:
    """The fault type named, its strength, and the evidence of every candidate."""

    fault: str = "healthy"
    score: float = 0.0                      # the winner's first line / floor
    floor: float = 0.0
    evidence: dict[str, list[Line]] = field(default_factory=dict)
    rules: Rules = DEFAULT_RULES            # the rules it was made with
    mean_envelope: float = 0.0              # the envelope's mean (the depth's reference)

    @property
    def code(self) -> int:
        return FAULT_TYPES.index(self.fault)

    def summary(self) -> str:
        if self.fault == "healthy":
            best = max(((lines[0].ratio, name) for name, lines in self.evidence.items()),
                       default=(0.0, ""))
            return ("healthy: no fault line above its threshold"
                    + (f" (strongest: {best[1]} {best[0]:.1f}x floor)" if best[1] else ""))
        lines = self.evidence[self.fault]
        shown = [ln.describe() for ln in lines if ln.ratio >= self.rules.confirm]
        weak = ("" if self.strong else
                f" (weak evidence: below {self.rules.strong_of(self.fault):g}x the floor)")
        return f"{self.fault}{weak}: " + ", ".join(shown)

    @property
    def strong(self) -> bool:
        return self.fault != "healthy" and self.score >= self.rules.strong_of(self.fault)


def _candidates(fr: FaultFrequencies) -> dict[str, list[tuple[str, float]]]:
    """For each fault type its first line, then its confirming lines."""
    return {
        "outer race": [("BPFO", fr.bpfo), ("2 BPFO", 2 * fr.bpfo), ("3 BPFO", 3 * fr.bpfo)],
        "inner race": [("BPFI", fr.bpfi), ("BPFI - fs", fr.bpfi - fr.shaft),
                       ("BPFI + fs", fr.bpfi + fr.shaft), ("2 BPFI", 2 * fr.bpfi)],
        "rolling element": [("2 BSF", 2 * fr.bsf), ("2 BSF - FTF", 2 * fr.bsf - fr.ftf),
                            ("2 BSF + FTF", 2 * fr.bsf + fr.ftf), ("FTF", fr.ftf),
                            ("BSF", fr.bsf)],
    }


def fault_range_top(fr: FaultFrequencies) -> float:
    """The top of the fault-frequency range of an envelope spectrum (Hz): 2.2x the highest
    first line of the fault types (or 3 BPFO)."""
    return 2.2 * max(fr.bpfi, 2 * fr.bsf, 3 * fr.bpfo)


def envelope_floor(f: np.ndarray, a: np.ndarray, fr: FaultFrequencies) -> float:
    """The floor of an envelope spectrum: its median from FTF/2 to :func:`fault_range_top`
    (0 if that range is empty)."""
    top = fault_range_top(fr)
    band = (f >= 0.5 * fr.ftf) & (f <= top)
    return float(np.median(a[band])) if band.sum() >= 8 else 0.0


def peak_near(f: np.ndarray, a: np.ndarray, f0: float) -> tuple[float, float]:
    """(frequency, amplitude) of the largest value within +-SEARCH f0 plus one bin of f0."""
    df = f[1] - f[0]
    sel = np.abs(f - f0) <= SEARCH * f0 + df
    if not sel.any():
        return f0, 0.0
    i = int(np.argmax(np.where(sel, a, -1.0)))
    return float(f[i]), float(a[i])


def diagnose(f: np.ndarray, a: np.ndarray, fr: FaultFrequencies,
             mean_envelope: float, rules: Rules = DEFAULT_RULES) -> Diagnosis:
    """The fault type of an envelope spectrum (f in Hz, amplitudes ``a``) whose envelope
    has mean ``mean_envelope``, by ``rules``."""
    out = Diagnosis(rules=rules, mean_envelope=float(mean_envelope))
    if fr.bpfo <= 0.0 or f.size < 8:
        return out
    band = (f >= 0.5 * fr.ftf) & (f <= fault_range_top(fr))
    if band.sum() < 8:
        return out
    floor = envelope_floor(f, a, fr)
    out.floor = floor
    if floor <= 0.0:
        floor = max(float(a[band].max()), 1e-300) * 1e-12
    first, confirm, amplitude = [], [], []
    for fault, lines in _candidates(fr).items():
        found = []
        for name, f0 in lines:
            fh, amp = peak_near(f, a, f0)
            found.append(Line(name, f0, fh, amp, amp / floor))
        out.evidence[fault] = found
        first.append(found[0].ratio)
        confirm.append(max(ln.ratio for ln in found[1:]))
        amplitude.append(found[0].amplitude)
    code, score = decide(np.array(first), np.array(confirm), np.array(amplitude),
                         np.float64(mean_envelope), rules.lines, rules.confirm, rules.depth)
    out.fault, out.score = FAULT_TYPES[int(code)], float(score)
    return out


def decide(first: np.ndarray, confirm: np.ndarray, amplitude: np.ndarray,
           mean_envelope: np.ndarray, lines, confirm_min: float = CONFIRM,
           depth: float = DEPTH) -> tuple[np.ndarray, np.ndarray]:
    """The decision of :func:`diagnose` on the lines it read, for one window or many: per
    fault type (last axis, FAULT_TYPES[1:] order) the first line's ratio to the floor
    ``first``, the best confirming line's ratio ``confirm`` and the first line's
    ``amplitude``, with the envelope's mean ``mean_envelope`` (one per window). A fault is
    named when its first line reaches its threshold in ``lines``, modulates the envelope by
    ``depth`` of its mean and a confirming line reaches ``confirm_min``; the strongest first
    line of the named wins (the first of equals). ``lines`` may carry leading axes (a grid
    of rule sets, monitor/tuning.py): the result has them in front. Returns (code: 0
    healthy, 1.. the fault type; score: the winner's first-line ratio, 0 if healthy)."""
    lines = np.asarray(lines, dtype=np.float64)
    lines = lines.reshape(lines.shape[:-1] + (1,) * (first.ndim - 1) + (3,))
    named = ((first >= lines) & (amplitude >= depth * np.asarray(mean_envelope)[..., None])
             & (confirm >= confirm_min))
    score = np.where(named, first, 0.0)
    best = np.argmax(score, axis=-1)
    top = np.take_along_axis(score, best[..., None], axis=-1)[..., 0]
    return np.where(top > 0.0, best + 1, 0), top

__all__ = ["CONFIRM", "DEFAULT_RULES", "DEPTH", "Diagnosis", "FAULT_TYPES", "FaultFrequencies",
           "LINE", "LINE_OUTER", "Line", "Rules", "SEARCH", "STRONG", "decide", "diagnose",
           "envelope_floor", "fault_range_top", "peak_near"]
