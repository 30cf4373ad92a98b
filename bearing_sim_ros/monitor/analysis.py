"""Condition-monitoring indicators over a sliding window of DAQ blocks.

Block by block at any DAQ rate: RMS, peak, crest factor, kurtosis, the amplitude
spectrum and its values at BPFO and harmonics, the envelope spectrum (band-pass
around a structural resonance, chosen by spectral kurtosis unless given, then
demodulation) and its BPFO harmonics. With the N_LZ channel and the impact events it
attributes each impulse of the waveform to load redistribution (an N_LZ change just
before it), to the defect (an impact just before it) or to neither: the separation
the paper asks for. Gaps in the stamps are detected and reported; the window restarts
after a gap rather than bridging it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from ..config.settings import MonitorSettings
from .diagnosis import DEFAULT_RULES, Diagnosis, FaultFrequencies, Rules, diagnose

#: indicator names in the order of the numeric indicator topic
INDICATORS = ("rms", "peak", "crest_factor", "kurtosis", "bpfo_1x", "bpfo_2x", "bpfo_3x",
              "bpfo_4x", "env_bpfo_1x", "env_bpfo_2x", "env_bpfo_3x", "env_bpfo_4x",
              "band_low_hz", "band_high_hz", "dominant_hz", "impulses_defect", "impulses_load_zone",
              "impulses_unexplained", "gaps", "fault_type", "fault_score", "env_bpfi_1x",
              "env_2bsf_1x")


#: rms (m/s^2) below which the waveform's shape indicators are not evaluated: far below any
#: accelerometer's noise floor (the default sensor's is 0.04 m/s^2 at 51.2 kHz)
QUIET = 1e-6
_DEFAULT = MonitorSettings()  # the node's parameters: one source of the default levels


@dataclass
class Thresholds:
    """(warn, error) levels; an indicator at or above a level raises the status."""

    kurtosis: tuple[float, float] = (_DEFAULT.kurtosis_warn, _DEFAULT.kurtosis_error)
    crest_factor: tuple[float, float] = (_DEFAULT.crest_warn, _DEFAULT.crest_error)
    # envelope amplitude at 1X BPFO, m/s^2
    env_bpfo_1x: tuple[float, float] = (_DEFAULT.envelope_warn, _DEFAULT.envelope_error)


@dataclass
class Gap:
    at_ns: int          # stamp where the missing samples start
    missing: int        # samples missing (negative: overlap / repeated samples)


@dataclass(frozen=True)
class Spectra:
    """The spectra a report read its indicators from (monitor/live_view.py draws them):
    the amplitude spectrum (f, a) of the window, the band the envelope was demodulated in
    and the envelope's amplitude spectrum (fe, ae); None where not computed."""

    f: np.ndarray
    a: np.ndarray
    band: tuple[float, float] | None = None
    fe: np.ndarray | None = None
    ae: np.ndarray | None = None


@dataclass
class Report:
    values: dict[str, float]
    level: int = 0                       # 0 OK, 1 WARN, 2 ERROR (diagnostic_msgs levels)
    reasons: list[str] = field(default_factory=list)
    window_samples: int = 0
    #: the fault type read from the envelope spectrum (monitor/diagnosis.py), when assessed
    diagnosis: Diagnosis | None = None
    #: the window's spectra (when the shaft turns)
    spectra: Spectra | None = None
    #: stamp of the window's first sample (ns) and its length (samples)
    window_start_ns: int | None = None


def kurtosis(x: np.ndarray) -> float:
    d = x - x.mean()
    v = np.mean(d * d)
    return float(np.mean(d ** 4) / (v * v)) if v > 0 else 0.0


@lru_cache(maxsize=8)
def hann(n: int) -> np.ndarray:
    """np.hanning(n), kept (a 1 s window at 2 MHz takes 25 ms to build); read only."""
    w = np.hanning(n)
    w.flags.writeable = False
    return w


def amplitude_spectrum(x: np.ndarray, rate: float) -> tuple[np.ndarray, np.ndarray]:
    w = hann(x.size)
    return (np.fft.rfftfreq(x.size, 1.0 / rate),
            np.abs(np.fft.rfft((x - x.mean()) * w)) * 2.0 / w.sum())


def line_amplitude(x: np.ndarray, rate: float, f0: float) -> float:
    """Amplitude (the signal's units) of the sinusoid at exactly ``f0`` Hz: the Hann-windowed
    Fourier sum at that frequency, not at the nearest bin (a line between two bins reads up
    to 15 % low there)."""
    w = hann(x.size)
    t = np.arange(x.size) / rate
    return float(2.0 * np.abs(np.sum((x - x.mean()) * w * np.exp(-2j * np.pi * f0 * t)))
                 / w.sum())


def harmonic_peaks(f: np.ndarray, spec: np.ndarray, f0: float, n: int = 4) -> list[float]:
    """Largest amplitude within one bin (or 1 %) of k f0, k = 1..n."""
    df = f[1] - f[0] if f.size > 1 else 1.0
    out = []
    for k in range(1, n + 1):
        sel = np.abs(f - k * f0) <= max(df, 0.01 * k * f0)
        out.append(float(spec[sel].max()) if sel.any() else float("nan"))
    return out


def dominant_line(f: np.ndarray, spec: np.ndarray, f_max: float, f_min: float = 5.0) -> float:
    """Frequency of the strongest spectral line in [f_min, f_max] (Hz)."""
    sel = (f >= f_min) & (f <= f_max)
    return float(f[sel][np.argmax(spec[sel])]) if sel.any() else float("nan")


def spectral_kurtosis_band(x: np.ndarray, rate: float, f_min: float, nperseg: int = 256
                           ) -> tuple[float, float]:
    """The band (Hz) around the frequency of largest spectral kurtosis above f_min.

    SK(f) = <|X|^4> / <|X|^2>^2 - 2 over STFT frames (Antoni's estimator); the band is one
    octave centred (geometrically) on the maximum, kept below 0.45 fs.
    """
    hop = nperseg // 2
    frames = (x.size - nperseg) // hop + 1
    if frames < 8:
        return (max(f_min, 0.1 * rate), 0.45 * rate)
    idx = np.arange(nperseg)[None, :] + hop * np.arange(frames)[:, None]
    X = np.abs(np.fft.rfft(x[idx] * hann(nperseg), axis=1)) ** 2
    sk = np.mean(X * X, axis=0) / np.maximum(np.mean(X, axis=0) ** 2, 1e-300) - 2.0
    f = np.fft.rfftfreq(nperseg, 1.0 / rate)
    ok = (f >= f_min) & (f <= 0.45 * rate)
    if not ok.any():
        return (max(f_min, 0.1 * rate), 0.45 * rate)
    fc = float(f[ok][np.argmax(sk[ok])])
    return (max(f_min, fc / math.sqrt(2)), min(0.45 * rate, fc * math.sqrt(2)))


def envelope(x: np.ndarray, rate: float, band: tuple[float, float]) -> np.ndarray:
    """|analytic signal| of x band-passed to ``band`` (FFT mask)."""
    X = np.fft.fft(x - x.mean())
    f = np.fft.fftfreq(x.size, 1.0 / rate)
    X[(np.abs(f) < band[0]) | (np.abs(f) > band[1])] = 0.0
    X[f < 0] = 0.0
    X[f > 0] *= 2.0
    return np.abs(np.fft.ifft(X))


def find_impulses(x: np.ndarray, rate: float, refractory: float, jump: float = 4.0,
                  floor: float = 0.05) -> np.ndarray:
    """Sample indices of impulse onsets: where the short-term RMS (0.25 ms) exceeds
    ``jump`` times the RMS of the preceding 2 ms and ``floor`` times the largest
    short-term RMS of the window; at most one onset per ``refractory`` seconds."""
    short = max(2, int(round(2.5e-4 * rate)))
    long = max(short + 1, int(round(2e-3 * rate)))
    if x.size < long + short + 2:
        return np.zeros(0, dtype=np.int64)
    c = np.concatenate([[0.0], np.cumsum((x - np.mean(x)) ** 2)])
    i = np.arange(long, x.size - short)
    e_short = np.sqrt((c[i + short] - c[i]) / short)
    e_before = np.sqrt((c[i] - c[i - long]) / long)
    cand = i[(e_short > jump * e_before) & (e_short > floor * e_short.max())]
    out, last = [], -np.inf
    gap = refractory * rate
    for j in cand:
        if j - last > gap:
            out.append(j)
            last = j
    return np.array(out, dtype=np.int64)


class BlockAnalyzer:
    """Feed blocks in arrival order; :meth:`report` computes the indicators."""

    def __init__(self, rate: float, bpfo: float, window: float = 1.0,
                 band: tuple[float, float] | None = None, spectral_kurtosis: bool = True,
                 thresholds: Thresholds | None = None, attribution_window: float = 2e-3,
                 defect_lead: float = 5e-4, frequencies: FaultFrequencies | None = None,
                 exact_window: bool = False, rules: Rules = DEFAULT_RULES) -> None:
        self.rate, self.bpfo = float(rate), float(bpfo)
        #: the bearing's fault frequencies: with them the report names the fault type
        self.frequencies = frequencies
        #: False for a recording without impact and N_LZ channels (impulses not attributed)
        self.attributable = True
        self.window = int(round(window * rate))
        #: True: the window holds exactly ``window`` samples (the live view's spectra, whose
        #: bins must not move); False: whole blocks, ``window`` samples or a block more
        self.exact_window = exact_window
        self.band, self.use_sk = band, spectral_kurtosis
        self.thresholds = thresholds or Thresholds()
        #: the fault-type decision rules (monitor/diagnosis.Rules)
        self.rules = rules
        self.attribution_window = attribution_window
        self.defect_lead = defect_lead  # the ball's way from the defect entry to the impact
        self.gaps: list[Gap] = []
        self._x: list[np.ndarray] = []
        self._n: list[np.ndarray] = []
        self._total = 0                  # samples in _x
        self._t0: int | None = None      # stamp of the first sample in the window (ns)
        self._next: int | None = None    # expected stamp of the next block
        self._impacts: list[int] = []

    # -- input ------------------------------------------------------------------
    def add_block(self, stamp_ns: int, samples: np.ndarray, n_lz: np.ndarray | None = None
                  ) -> None:
        if self._next is not None and abs(stamp_ns - self._next) > 1:
            missing = int(round((stamp_ns - self._next) * 1e-9 * self.rate))
            self.gaps.append(Gap(self._next, missing))
            self._x, self._n, self._t0 = [], [], None  # never bridge a gap
            self._total = 0
        if self._t0 is None:
            self._t0 = stamp_ns
        self._x.append(np.asarray(samples, dtype=np.float64))
        self._n.append(np.asarray(n_lz if n_lz is not None else np.zeros(len(samples)), np.int16))
        self._next = stamp_ns + round(len(samples) * 1e9 / self.rate)
        self._trim()

    def add_impact(self, stamp_ns: int) -> None:
        self._impacts.append(stamp_ns)

    def _trim(self) -> None:
        self._total += self._x[-1].size if self._x else 0
        while self._x and self._total - self._x[0].size >= self.window:
            drop = self._x.pop(0)
            self._n.pop(0)
            self._total -= drop.size
            self._t0 += round(drop.size * 1e9 / self.rate)
        if self.exact_window and self._total > self.window:  # cut the first block's head
            cut = self._total - self.window
            self._x[0], self._n[0] = self._x[0][cut:], self._n[0][cut:]
            self._total -= cut
            self._t0 += round(cut * 1e9 / self.rate)
        if self._t0 is not None:
            self._impacts = [t for t in self._impacts if t >= self._t0 - 10**9]

    # -- output -----------------------------------------------------------------
    @property
    def full(self) -> bool:
        """The window holds ``window`` samples."""
        return self._total >= self.window

    def samples(self) -> tuple[np.ndarray, np.ndarray]:
        if not self._x:
            return np.zeros(0), np.zeros(0, np.int16)
        return np.concatenate(self._x), np.concatenate(self._n)

    def report(self) -> Report:
        x, n = self.samples()
        v: dict[str, float] = {k: float("nan") for k in INDICATORS}
        v["gaps"] = float(len(self.gaps))
        if x.size < 64:
            return Report(v, 0, ["waiting for samples"], x.size)
        rms = float(np.sqrt(np.mean(x * x)))
        peak = float(np.max(np.abs(x)))
        v.update(rms=rms, peak=peak, crest_factor=peak / rms if rms > 0 else 0.0,
                 kurtosis=kurtosis(x))
        diagnosis = spectra = None
        if self.bpfo > 0.0:  # at standstill no ball passes: no BPFO lines to look at
            diagnosis, spectra = self._spectral(x, v)
        counts = self.attribute(x, n)
        v.update(impulses_defect=counts[0], impulses_load_zone=counts[1],
                 impulses_unexplained=counts[2])
        report = self._levels(v, x.size)
        report.diagnosis, report.spectra, report.window_start_ns = diagnosis, spectra, self._t0
        if diagnosis is not None:
            report.reasons.append("fault type " + diagnosis.summary())
        return report

    def _spectral(self, x: np.ndarray, v: dict[str, float]
                  ) -> tuple[Diagnosis | None, Spectra]:
        """Spectrum and envelope spectrum at the BPFO harmonics into ``v``; the fault type
        from the envelope spectrum when the bearing's frequencies are known; the spectra."""
        f, spec = amplitude_spectrum(x, self.rate)
        for k, a in enumerate(harmonic_peaks(f, spec, self.bpfo), 1):
            v[f"bpfo_{k}x"] = a
        v["dominant_hz"] = dominant_line(f, spec, 5.5 * self.bpfo)
        band = self.band
        if band is None and self.rate / 2 > 20 * self.bpfo:
            band = (spectral_kurtosis_band(x, self.rate, 10 * self.bpfo) if self.use_sk
                    else (10 * self.bpfo, 0.45 * self.rate))
        if band is not None:
            e = envelope(x, self.rate, band)
            fe, se = amplitude_spectrum(e, self.rate)
            env = harmonic_peaks(fe, se, self.bpfo)
            for k, a in enumerate(env, 1):
                v[f"env_bpfo_{k}x"] = a
            v["band_low_hz"], v["band_high_hz"] = band
            if np.nanmax(env) > 1e-3 * max(v["rms"], 1e-12):
                v["dominant_hz"] = dominant_line(fe, se, 5.5 * self.bpfo)
            if self.frequencies is not None and v["rms"] >= QUIET:
                d = diagnose(fe, se, self.frequencies, float(np.mean(e)), self.rules)
                v["fault_type"], v["fault_score"] = float(d.code), d.score
                v["env_bpfi_1x"] = d.evidence["inner race"][0].amplitude
                v["env_2bsf_1x"] = d.evidence["rolling element"][0].amplitude
                return d, Spectra(f, spec, band, fe, se)
            return None, Spectra(f, spec, band, fe, se)
        return None, Spectra(f, spec)

    def _levels(self, v: dict[str, float], size: int) -> Report:
        level, reasons = 0, []
        th = self.thresholds
        if v["rms"] < QUIET:  # rounding noise of a machine at rest: its shape means nothing
            v["kurtosis"] = v["crest_factor"] = float("nan")
            reasons.append(f"signal rms {v['rms']:.3g} m/s^2 below {QUIET:g}: at rest")
        for name, value, (warn, err) in (("kurtosis", v["kurtosis"], th.kurtosis),
                                          ("crest_factor", v["crest_factor"], th.crest_factor),
                                          ("envelope 1X BPFO", v["env_bpfo_1x"], th.env_bpfo_1x)):
            for lvl, limit in ((2, err), (1, warn)):
                if value >= limit:
                    level = max(level, lvl)
                    reasons.append(f"{name} {value:.2f} >= {limit:g}")
                    break
        if self.gaps:
            level = max(level, 1)
            reasons.append(f"{len(self.gaps)} gap(s) in the input stream, last at "
                           f"{self.gaps[-1].at_ns} ns: {self.gaps[-1].missing} samples missing")
        return Report(v, level, reasons, size)

    def attribute(self, x: np.ndarray, n: np.ndarray) -> tuple[int, int, int]:
        """(defect, load redistribution, unexplained) impulse counts in the window.

        An impulse whose onset lies between ``defect_lead`` (+ a quarter of the attribution
        window) before an impact and the attribution window after it belongs to the defect:
        the ball's sink, which unloads it and changes N_LZ, is part of the defect event. Else
        an N_LZ change within the same window makes it load redistribution.
        """
        # at most one onset per eighth of a ball pass (1 ms at standstill)
        refractory = 1.0 / (8.0 * self.bpfo) if self.bpfo > 0.0 else 1e-3
        idx = find_impulses(x, self.rate, refractory=refractory)
        if idx.size == 0:
            return 0, 0, 0
        t = self._t0 + np.round(idx * 1e9 / self.rate).astype(np.int64)
        win = int(self.attribution_window * 1e9)
        lead = int(self.defect_lead * 1e9) + win // 4
        changes = self._t0 + np.round(
            np.flatnonzero(np.diff(n.astype(int)) != 0) * 1e9 / self.rate).astype(np.int64)
        impacts = np.array(self._impacts, dtype=np.int64)
        defect = load = other = 0
        for ti in t:
            if impacts.size and np.any((ti - impacts >= -lead) & (ti - impacts <= win)):
                defect += 1
            elif changes.size and np.any((ti - changes >= -win // 4) & (ti - changes <= win)):
                load += 1
            else:
                other += 1
        return defect, load, other
