"""The transmission path between the outer ring and the accelerometer, and the broadband
vibration of a running machine (``transmission.*``; off by default: the sensor reads the
housing as the paper's model gives it).

The accelerometer sits on a structure (the housing's wall, a bracket, the motor end) whose
modes the bearing's motion excites. Each mode k (frequency f_k, damping ratio zeta_k,
participation p_k) is a base-excited oscillator driven by the housing's acceleration a
(Rao, Mechanical Vibrations, Sec. 3.6). An accelerometer on the mode's mass reads its
absolute acceleration (``mode_reading: absolute``, the default)

    T_k(s) = (2 zeta_k w_k s + w_k^2) / (s^2 + 2 zeta_k w_k s + w_k^2),   w_k = 2 pi f_k

(1 at low frequency, about 1 / (2 zeta_k) at f_k, falling as (f_k / f)^2 above it: the
structure does not follow faster motion); its motion relative to the base is

    R_k(s) = s^2 / (s^2 + 2 zeta_k w_k s + w_k^2) = 1 - T_k(s)

(0 at low frequency, 1 / (2 zeta_k) at f_k, 1 above; ``mode_reading: relative``, the form
until 2026-12-21 and the committed CWRU block's, which passes everything above the modes),
and the sensor reads

    a_sensor = g a + sum_k p_k M_k(a),   M_k = T_k or R_k,

g (``direct``) the part of the housing's own motion it sees (1: the paper's model, the
default with every p_k = 0). The sections compute R_k; p_k T_k is p_k - p_k R_k, its
constant part added to g. A running machine adds broadband vibration at the housing
(motor, fan, coupling, other bearings): white Gaussian noise of ``machine_noise``
((m/s^2)/sqrt(Hz), seeded; optionally modulated once per revolution by
``noise_modulation``, rotor-borne sources), which goes through the same path, so it shows
the structure's resonances as a real record's floor does (McFadden & Smith 1984; Randall &
Antoni 2011, Sec. 1: the signal "is modified by the transmission path"). Vibration that
reaches the sensor through its own path (``band_noise``: another component ringing in a
band) is white noise through the band-pass 2 zeta_n w_n s / (s^2 + 2 zeta_n w_n s + w_n^2),
or through two of them in cascade (``band_noise_order`` 2: its skirts fall twice as fast),
added after the modes from its own stream.

**Where it runs** (issue 27). The path is linear and time-invariant, so it commutes with the
DAQ's anti-aliasing decimators: the virtual DAQ applies it after the integer stages of its
cascade whose output rate stays above TAP_MARGIN times the band it must be exact in
(:func:`exact_band`: what the DAQ keeps, 0.55 fs, and every mode and the noise band), e.g.
at 125 kHz for a 12 kHz DAQ instead of the simulation's 2 MHz. There each section is the
mode's exact poles (z = e^(s_k T)) over a numerator of FIT_TAPS taps fitted by least squares
to the continuous R_k (or band-pass) over 0 .. the DAQ's band: within FIT_TOLERANCE of the
response's peak there (measured and checked at construction; a mode that cannot be fitted
keeps the simulation's rate). Where no stage qualifies (a 2 MHz DAQ) it runs at the
simulation's rate with the bilinear transform prewarped at f_k, as before (exact to 1e-5 at
every frequency a DAQ below 1 MHz keeps). The noises are white over the rate they are drawn
at (its band reaches the DAQ's, whose filter keeps the density below 0.45 fs): drawn at the
path's rate they have the same density, spectrum and statistics as drawn at 2 MHz, in
another realisation (docs/daq.md). Compiled, states carried across chunks, the noise drawn
sample by sample in order (physics/noise.py) and the modulation's phase from the shaft angle
of each sample (absolute anchors): any chunking gives the same samples.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..physics.noise import NormalStream
from .parameters import Transmission
from .rotor import RotorHarmonics

#: modes of transmission.* (mode1..mode3)
N_MODES = 3
#: the path runs at a rate of the DAQ's cascade at least this many times its exact band
TAP_MARGIN = 11.0
#: numerator taps of a section fitted at such a rate
FIT_TAPS = 10
#: the largest deviation of a fitted section from the continuous response over the band it
#: is fitted in, relative to the response's peak there (the DAQ filter's own pass-band
#: ripple is 1e-4 dB, 1.2e-5)
FIT_TOLERANCE = 1e-5
#: the shaft's largest angle step between exact evaluations of the modulation's phase
#: (rad; between them the phase is turned by a Taylor series exact to 1e-16 there), at the
#: fastest shaft the parameters allow
ANCHOR_ANGLE = 0.3
_MAX_SHAFT = 2.0 * math.pi * 20000.0 / 60.0  # speed_rpm's upper bound (rad/s)


def _bilinear(f0: float, zeta: float, rate: float, band: bool = False
              ) -> tuple[np.ndarray, np.ndarray]:
    """(b, a) of R(s) = s^2 / (s^2 + 2 zeta w0 s + w0^2), or with ``band`` of the band-pass
    2 zeta w0 s / (s^2 + 2 zeta w0 s + w0^2) (1 at f0), by the bilinear transform prewarped
    at f0."""
    w0 = 2.0 * math.pi * f0
    c = w0 / math.tan(w0 / (2.0 * rate))  # s = c (1 - z^-1) / (1 + z^-1)
    d2, d1, d0 = 1.0, 2.0 * zeta * w0, w0 * w0
    b = (np.array([d1 * c, 0.0, -d1 * c]) if band else
         np.array([c * c, -2.0 * c * c, c * c]))
    a = np.array([d2 * c * c + d1 * c + d0, 2.0 * (d0 - d2 * c * c), d2 * c * c - d1 * c + d0])
    return b / a[0], a / a[0]


def continuous(f0: float, zeta: float, f_hz: np.ndarray, band: bool = False) -> np.ndarray:
    """R(2 pi i f) of a mode (or the band-pass with ``band``), complex."""
    w0 = 2.0 * math.pi * f0
    s = 2j * math.pi * np.asarray(f_hz, dtype=np.float64)
    return (2.0 * zeta * w0 * s if band else s * s) / (s * s + 2.0 * zeta * w0 * s + w0 * w0)


def digital(b: np.ndarray, a: np.ndarray, rate: float, f_hz: np.ndarray) -> np.ndarray:
    """The response of sum b_j z^-j / sum a_j z^-j at f_hz, complex."""
    z = np.exp(-2j * math.pi * np.asarray(f_hz, dtype=np.float64) / rate)
    return np.polyval(b[::-1], z) / np.polyval(a[::-1], z)


def fitted(f0: float, zeta: float, rate: float, band_hz: float, band: bool = False
           ) -> tuple[np.ndarray, np.ndarray, float]:
    """(b, a, deviation): the section at ``rate`` with the mode's exact poles and FIT_TAPS
    numerator taps, least squares on 0 .. band_hz, and its largest deviation there from the
    continuous response relative to that response's peak."""
    w0 = 2.0 * math.pi * f0
    pole = np.exp((-zeta * w0 + 1j * w0 * math.sqrt(max(1.0 - zeta * zeta, 0.0))) / rate)
    a = np.array([1.0, -2.0 * pole.real, abs(pole) ** 2])
    f = np.linspace(0.0, band_hz, 4000)
    target = continuous(f0, zeta, f, band)
    z = np.exp(-2j * math.pi * f / rate)
    rhs = target * (a[0] + a[1] * z + a[2] * z * z)
    basis = np.column_stack([z ** k for k in range(FIT_TAPS)])
    b, *_ = np.linalg.lstsq(np.vstack([basis.real, basis.imag]),
                            np.concatenate([rhs.real, rhs.imag]), rcond=None)
    dev = float(np.max(np.abs(digital(b, a, rate, f) - target)) / np.max(np.abs(target)))
    return b, a, dev


def exact_band(config: Transmission, daq_rate: float) -> float:
    """The band (Hz) a path running at a DAQ's tap must be exact in: what the DAQ keeps
    (its filter passes 0.45 fs and folds nothing onto 0 .. 0.55 fs), every active mode and
    the noise band."""
    f = [0.55 * daq_rate] + [getattr(config, f"mode{k}_hz") for k in range(1, N_MODES + 1)
                             if getattr(config, f"mode{k}_participation") != 0.0]
    if config.band_noise > 0.0:
        f.append(config.band_noise_hz)
    return max(f)


@njit(cache=True, nogil=True)
def _sections(x, direct, gains, b, a, state, out):
    """out = direct x + sum_k gains[k] H_k(x), each H_k = sum_j b[k, j] z^-j over
    sum_j a[k, j] z^-j (a[k, 0] = 1; a padded with zeros to b's length) in transposed
    direct form II with its state (len - 1 values) carried in ``state[k]``: the fitted
    sections at a tap of the DAQ's cascade (the biquads of the simulation's rate run in
    :func:`_biquad_path`)."""
    n_modes, taps = b.shape
    last = taps - 1
    for i in range(x.shape[0]):
        xi = x[i]
        acc = direct * xi
        for k in range(n_modes):
            y = b[k, 0] * xi + state[k, 0]
            for j in range(last - 1):
                state[k, j] = b[k, j + 1] * xi - a[k, j + 1] * y + state[k, j + 1]
            state[k, last - 1] = b[k, last] * xi - a[k, last] * y
            acc += gains[k] * y
        out[i] = acc


@njit(cache=True, nogil=True)
def _biquad_path(x, noise, scale, factors, direct, gains, b, a, state, band_noise, band_scale,
                 bb, ba, band_state, out):
    """The whole path at the simulation's rate in one pass, sample by sample: the machine
    noise added to x (``noise`` empty: none), direct x plus each mode's gain times its
    biquad (up to N_MODES, state in registers), plus the band noise's source through its
    biquad, or its two in cascade (rows of bb, ba; ``band_noise`` empty: none);
    ``factors`` the modulation (empty: 1). The sums of
    :func:`_add_noise` and :func:`_sections` in their order, so the same bits; the modes'
    and the band's recursions interleave (each is one long chain of dependent operations,
    which alone leaves the core idle)."""
    nm = b.shape[0]
    noisy, band, modulated = noise.shape[0] > 0, band_noise.shape[0] > 0, factors.shape[0] > 0
    z = 0.0
    g0 = gains[0] if nm > 0 else z
    g1 = gains[1] if nm > 1 else z
    g2 = gains[2] if nm > 2 else z
    p = np.zeros((N_MODES, 5))  # b0 b1 b2 a1 a2 of each mode
    s = np.zeros((N_MODES, 2))
    for k in range(nm):
        p[k, 0], p[k, 1], p[k, 2], p[k, 3], p[k, 4] = b[k, 0], b[k, 1], b[k, 2], a[k, 1], a[k, 2]
        s[k, 0], s[k, 1] = state[k, 0], state[k, 1]
    b00, b01, b02, a01, a02 = p[0, 0], p[0, 1], p[0, 2], p[0, 3], p[0, 4]
    b10, b11, b12, a11, a12 = p[1, 0], p[1, 1], p[1, 2], p[1, 3], p[1, 4]
    b20, b21, b22, a21, a22 = p[2, 0], p[2, 1], p[2, 2], p[2, 3], p[2, 4]
    s00, s01, s10, s11, s20, s21 = s[0, 0], s[0, 1], s[1, 0], s[1, 1], s[2, 0], s[2, 1]
    q0, q1, q2, qa1, qa2 = z, z, z, z, z
    t0, t1 = z, z
    r0, r1, r2, ra1, ra2 = z, z, z, z, z  # the band's second section (band_noise_order 2)
    u0, u1 = z, z
    band2 = band and bb.shape[0] > 1
    if band:
        q0, q1, q2, qa1, qa2 = bb[0, 0], bb[0, 1], bb[0, 2], ba[0, 1], ba[0, 2]
        t0, t1 = band_state[0, 0], band_state[0, 1]
    if band2:
        r0, r1, r2, ra1, ra2 = bb[1, 0], bb[1, 1], bb[1, 2], ba[1, 1], ba[1, 2]
        u0, u1 = band_state[1, 0], band_state[1, 1]
    for i in range(x.shape[0]):
        xi = x[i]
        f = factors[i] if modulated else 1.0
        if noisy:
            xi = xi + scale * f * noise[i] if modulated else xi + scale * noise[i]
        acc = direct * xi
        if nm > 0:
            y = b00 * xi + s00
            s00 = b01 * xi - a01 * y + s01
            s01 = b02 * xi - a02 * y
            acc += g0 * y
        if nm > 1:
            y = b10 * xi + s10
            s10 = b11 * xi - a11 * y + s11
            s11 = b12 * xi - a12 * y
            acc += g1 * y
        if nm > 2:
            y = b20 * xi + s20
            s20 = b21 * xi - a21 * y + s21
            s21 = b22 * xi - a22 * y
            acc += g2 * y
        if band:
            src = (z + band_scale * f * band_noise[i] if modulated
                   else z + band_scale * band_noise[i])
            y = q0 * src + t0
            t0 = q1 * src - qa1 * y + t1
            t1 = q2 * src - qa2 * y
            if band2:
                w = y
                y = r0 * w + u0
                u0 = r1 * w - ra1 * y + u1
                u1 = r2 * w - ra2 * y
            acc += y
        out[i] = acc
    s[0, 0], s[0, 1], s[1, 0], s[1, 1], s[2, 0], s[2, 1] = s00, s01, s10, s11, s20, s21
    for k in range(nm):
        state[k, 0], state[k, 1] = s[k, 0], s[k, 1]
    if band:
        band_state[0, 0], band_state[0, 1] = t0, t1
    if band2:
        band_state[1, 0], band_state[1, 1] = u0, u1


#: 1 / (k (k + 1)) for the Taylor factors of cos d (k odd) and sin d (k even), multiplied
#: rather than divided (a division costs four multiplications' time in this loop)
_INV = tuple(1.0 / (k * (k + 1)) for k in range(1, 15))


@njit(cache=True, nogil=True)
def _phase_factors(angles, j0, spacing, depth, phase, anchor, out):
    """out[i] = 1 + depth cos(angles[i] - phase) for the path's samples j0 + i: exact at
    every absolute multiple of ``spacing`` (kept in ``anchor``: its angle, cos and sin), in
    between turned from there by the angle's step d (|d| <= ANCHOR_ANGLE) with cos d, sin d
    to the 14th and 13th power (their next terms are below 1e-16), so the values depend on
    the sample's index only, not on the chunk it comes in. The samples between two anchors
    are one loop without a branch (vectorised by the compiler; the same operations per
    sample, so the same bits)."""
    c2, c4, c6, c8, c10, c12, c14 = (_INV[0], _INV[2], _INV[4], _INV[6], _INV[8], _INV[10],
                                     _INV[12])
    s3, s5, s7, s9, s11, s13 = _INV[1], _INV[3], _INV[5], _INV[7], _INV[9], _INV[11]
    n = angles.shape[0]
    th0, c0, s0 = anchor[0], anchor[1], anchor[2]
    start = 0
    r = j0 % spacing  # the first sample's place after its anchor; 0 for every later run
    while start < n:
        if r == 0:
            th0 = angles[start]
            c0 = math.cos(th0 - phase)
            s0 = math.sin(th0 - phase)
        end = min(n, start + spacing - r)
        r = 0
        for i in range(start, end):
            d = angles[i] - th0
            d2 = d * d
            cd = 1.0 - d2 * c2 * (1.0 - d2 * c4 * (1.0 - d2 * c6 * (1.0 - d2 * c8 * (
                1.0 - d2 * c10 * (1.0 - d2 * c12 * (1.0 - d2 * c14))))))
            sd = d * (1.0 - d2 * s3 * (1.0 - d2 * s5 * (1.0 - d2 * s7 * (1.0 - d2 * s9 * (
                1.0 - d2 * s11 * (1.0 - d2 * s13))))))
            out[i] = 1.0 + depth * (c0 * cd - s0 * sd)
        start = end
    anchor[0], anchor[1], anchor[2] = th0, c0, s0


@njit(cache=True, nogil=True)
def _add_noise(x, noise, scale, factors, out):
    """out = x + scale * factors * noise (factors empty: 1)."""
    if factors.shape[0]:
        for i in range(x.shape[0]):
            out[i] = x[i] + scale * factors[i] * noise[i]
    else:
        for i in range(x.shape[0]):
            out[i] = x[i] + scale * noise[i]


class TransmissionPath:
    """Stateful: the housing acceleration at ``rate`` (the simulation's, or a tap of the
    DAQ's cascade), chunk by chunk. ``fit_hz``: None, the bilinear sections of the
    simulation's rate; else the band (Hz) the DAQ keeps from here, in which the fitted
    sections are exact (:func:`fitted`; ValueError if one is not within FIT_TOLERANCE)."""

    def __init__(self, config: Transmission, rate: float, fit_hz: float | None = None) -> None:
        self.config, self.rate, self.fit_hz = config, float(rate), fit_hz
        modes = [(getattr(config, f"mode{k}_hz"), getattr(config, f"mode{k}_damping"),
                  getattr(config, f"mode{k}_participation")) for k in range(1, N_MODES + 1)]
        self.modes = [(f, z, p) for f, z, p in modes if p != 0.0 and f < 0.45 * self.rate]
        # the sections compute R_k; the absolute reading is p_k T_k = p_k - p_k R_k, whose
        # constant part joins the direct one (a mode above the rate's band: T_k = 1 there)
        absolute = config.mode_reading == "absolute"
        sign = -1.0 if absolute else 1.0
        self.direct = config.direct + (sum(p for _, _, p in modes) if absolute else 0.0)
        self._gains = np.array([sign * p for _, _, p in self.modes], dtype=np.float64)
        self._b, self._a, self.deviation = self._design([(f, z) for f, z, _ in self.modes])
        self._state = np.zeros((len(self.modes), self._b.shape[1] - 1))
        self.noise_rms = config.machine_noise * math.sqrt(self.rate / 2.0)
        self._noise = NormalStream(config.seed, 7)
        # the band's own source and path (an independent stream: machine_noise unchanged)
        self.band_rms = (config.band_noise * math.sqrt(self.rate / 2.0)
                         if config.band_noise_hz < 0.45 * self.rate else 0.0)
        if self.band_rms > 0.0:
            # band_noise_order sections of R_n, one after the other (rows of bb, ba)
            bb, ba, dev = self._design([(config.band_noise_hz, config.band_noise_damping)]
                                       * config.band_noise_order, band=True)
            self.deviation = max(self.deviation, dev)
            self._band_b, self._band_a = bb, ba
            self._band_state = np.zeros((bb.shape[0], bb.shape[1] - 1))
            self._band_noise = NormalStream(config.seed, 8)
        if self.deviation > FIT_TOLERANCE:
            raise ValueError(f"the path's sections deviate by {self.deviation:.2g} at "
                             f"{self.rate:g} Hz (more than {FIT_TOLERANCE:g})")
        self._harmonics = RotorHarmonics(config)
        spacing = int(ANCHOR_ANGLE * self.rate / _MAX_SHAFT)
        self._spacing = min(max(spacing, 1), 4096)
        self._anchor = np.zeros(3)
        self.n_in = 0

    def _band_sections(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(b, a, state) of the band noise's section (empty without one)."""
        if self.band_rms > 0.0:
            return self._band_b, self._band_a, self._band_state
        e = np.zeros((0, 3))
        return e, e, np.zeros((0, 2))

    def _design(self, modes: list[tuple[float, float]], band: bool = False
                ) -> tuple[np.ndarray, np.ndarray, float]:
        """(b, a) of each mode's section, stacked (a padded to b's taps), and the fitted
        ones' largest deviation (0 for the bilinear ones)."""
        taps = 3 if self.fit_hz is None else FIT_TAPS
        b, a, dev = np.zeros((len(modes), taps)), np.zeros((len(modes), taps)), 0.0
        for k, (f, z) in enumerate(modes):
            if self.fit_hz is None:
                bk, ak = _bilinear(f, z, self.rate, band)
            else:
                bk, ak, d = fitted(f, z, self.rate, self.fit_hz, band)
                dev = max(dev, d)
            b[k, :bk.size], a[k, :ak.size] = bk, ak
        return b, a, dev

    @property
    def enabled(self) -> bool:
        return (bool(self.modes) or self.noise_rms > 0.0 or self.band_rms > 0.0
                or self.direct != 1.0 or self._harmonics.enabled)

    @property
    def needs_shaft_angle(self) -> bool:
        return self._modulated or self._harmonics.enabled

    @property
    def _modulated(self) -> bool:
        return (self.noise_rms > 0.0 or self.band_rms > 0.0) and (
            self.config.noise_modulation > 0.0)

    def _factors(self, shaft_angle: np.ndarray | None, n: int) -> np.ndarray:
        """1 + m cos(theta_s - phase) per sample, or empty (unmodulated)."""
        if self.needs_shaft_angle and (shaft_angle is None
                                       or np.asarray(shaft_angle).shape[0] != n):
            raise ValueError("transmission.noise_modulation and rotor_harmonics need the "
                             "shaft angle of every sample")
        if not self._modulated:
            return np.zeros(0)
        out = np.empty(n)
        _phase_factors(np.asarray(shaft_angle, dtype=np.float64), self.n_in, self._spacing,
                       self.config.noise_modulation,
                       math.radians(self.config.noise_modulation_phase_deg), self._anchor, out)
        return out

    def apply(self, x: np.ndarray, shaft_angle: np.ndarray | None = None) -> np.ndarray:
        """The sensor's reading of the housing acceleration ``x`` (one chunk at the path's
        rate, in order); ``shaft_angle`` (rad, per sample) when the machine's vibration is
        modulated."""
        if not self.enabled:
            return x
        a_in = np.asarray(x, dtype=np.float64)
        n = a_in.shape[0]
        factors = self._factors(shaft_angle, n)
        if self.fit_hz is None:  # the simulation's rate, biquads: one pass
            empty = np.zeros(0)
            out = np.empty(n)
            _biquad_path(a_in, self._noise.normal(n) if self.noise_rms > 0.0 else empty,
                         self.noise_rms, factors, self.direct, self._gains, self._b, self._a,
                         self._state,
                         self._band_noise.normal(n) if self.band_rms > 0.0 else empty,
                         self.band_rms, *self._band_sections(), out)
            return self._finish(out, shaft_angle, n)
        if self.noise_rms > 0.0:
            noisy = np.empty(n)
            _add_noise(a_in, self._noise.normal(n), self.noise_rms, factors, noisy)
            a_in = noisy
        out = np.empty(n)
        _sections(a_in, self.direct, self._gains, self._b, self._a, self._state, out)
        if self.band_rms > 0.0:
            src = np.empty(n)
            _add_noise(np.zeros(n), self._band_noise.normal(n), self.band_rms, factors, src)
            band = np.empty(n)
            for k in range(self._band_b.shape[0]):  # the sections in cascade
                _sections(src, 0.0, np.ones(1), self._band_b[k:k + 1], self._band_a[k:k + 1],
                          self._band_state[k:k + 1], band)
                src, band = band, src
            out += src
        return self._finish(out, shaft_angle, n)

    def _finish(self, out: np.ndarray, shaft_angle: np.ndarray | None, n: int) -> np.ndarray:
        """The rotor's harmonics added (daq/rotor.py), the samples counted."""
        if self._harmonics.enabled:
            self._harmonics.add(shaft_angle, out)
        self.n_in += n
        return out

    def response(self, f_hz: np.ndarray) -> np.ndarray:
        """|a_sensor / a| at f_hz (the continuous-time transmissibility)."""
        h = np.full(np.shape(f_hz), self.direct, dtype=complex)
        for (f, z, _), g in zip(self.modes, self._gains):
            h += g * continuous(f, z, f_hz)
        return np.abs(h)


__all__ = ["FIT_TAPS", "FIT_TOLERANCE", "N_MODES", "TAP_MARGIN", "TransmissionPath",
           "continuous", "digital", "exact_band", "fitted"]
