"""The transmission path and the machine's vibration (daq/transmission.py): off by default,
transparent at low frequency, the modes' amplification where the formula puts it, chunk
invariance."""

import numpy as np
import pytest

from bearing_sim_ros.daq.parameters import DaqParameters
from bearing_sim_ros.daq.transmission import TransmissionPath

ON = {"transmission.mode1_hz": 3400.0, "transmission.mode1_damping": 0.03,
      "transmission.mode1_participation": 0.5, "transmission.mode2_hz": 1200.0,
      "transmission.mode2_participation": 0.2}


def _path(upd, rate=2e6):
    return TransmissionPath(DaqParameters().with_updates(upd).transmission, rate)


def test_off_by_default_is_the_identity():
    x = np.random.default_rng(0).standard_normal(1000)
    assert _path({}).apply(x) is x


@pytest.mark.parametrize("reading,low", [("relative", 1.0), ("absolute", 1.7)])
@pytest.mark.parametrize("f", [20.0, 1200.0, 3400.0, 6000.0])
def test_sine_response_equals_the_transmissibility(f, reading, low):
    """A sine at f comes out scaled by |g + sum p M_k(2 pi i f)| within 0.5 % (the bilinear
    transform at the simulation's 2 MHz, prewarped at each mode); at 20 Hz the relative
    reading is transparent (1 within 1e-3), the absolute one g + sum p_k (1.7)."""
    rate = 2e6
    path = _path({**ON, "transmission.mode_reading": reading}, rate)
    t = np.arange(int(0.5 * rate)) / rate
    y = path.apply(np.sin(2 * np.pi * f * t))[int(0.25 * rate):]  # after the transient
    got = np.sqrt(2 * np.mean(y * y))
    assert got == pytest.approx(float(path.response(np.array([f]))[0]), rel=0.005)
    if f == 20.0:
        assert got == pytest.approx(low, abs=1e-3)


def test_resonance_amplification_is_about_p_over_2_zeta():
    """One mode, g = 0, p = 1, zeta = 0.02: |M(f_k)| = 1 / (2 zeta) within 1 % in both
    readings; below the mode the relative reading is a high-pass (< 1e-4 at 10 Hz) and the
    absolute one 1 (within 1e-4); ten times above it (r = 10) the relative one is
    r^2 / |1 - r^2 + 2i zeta r| (1.010) and the absolute one |1 + 2i zeta r| / |1 - r^2 +
    2i zeta r| (0.0109: the (f_k / f)^2 fall, 0.01, and the damping's term), to 1e-9."""
    one = {"transmission.direct": 0.0, "transmission.mode1_participation": 1.0,
           "transmission.mode1_damping": 0.02}
    rel = _path({**one, "transmission.mode_reading": "relative"})
    ab = _path({**one, "transmission.mode_reading": "absolute"})
    f = np.array([10.0, 3400.0, 34000.0])
    r, a = rel.response(f), ab.response(f)
    assert r[1] == pytest.approx(1 / 0.04, rel=0.01) and a[1] == pytest.approx(1 / 0.04, rel=0.01)
    assert r[0] < 1e-4 and a[0] == pytest.approx(1.0, abs=1e-4)
    d = abs(1 - 100 + 2j * 0.02 * 10)
    assert r[2] == pytest.approx(100 / d, rel=1e-9)
    assert a[2] == pytest.approx(abs(1 + 2j * 0.02 * 10) / d, rel=1e-9)


@pytest.mark.parametrize("rate", [2e6, 5000.0])
def test_absolute_reading_is_the_relative_one_mirrored(rate):
    """g a + sum p_k T_k(a) = (g + sum p_k) a - sum p_k R_k(a), sample by sample (to 1e-12
    of the peak), machine noise included; at 5 kHz the 3.4 kHz mode is above the rate's
    band and the absolute reading keeps its p_k (T_k = 1 there) where the relative one
    drops it."""
    x = np.random.default_rng(4).standard_normal(20000)
    upd = {**ON, "transmission.direct": 0.3, "transmission.machine_noise": 0.01}
    ab = _path({**upd, "transmission.mode_reading": "absolute"}, rate).apply(x)
    g = 0.3 + 0.5 + 0.2
    mirrored = {**upd, "transmission.direct": g, "transmission.mode_reading": "relative",
                "transmission.mode1_participation": -0.5,
                "transmission.mode2_participation": -0.2}
    rel = _path(mirrored, rate).apply(x)
    assert np.max(np.abs(ab - rel)) <= 1e-12 * np.max(np.abs(rel))
    if rate < 1e4:
        assert _path({**upd, "transmission.mode_reading": "absolute"}, rate).direct == 1.0


def test_any_chunking_gives_the_same_samples():
    """Filter state and the machine's noise carry across blocks."""
    x = np.random.default_rng(1).standard_normal(20000)
    upd = {**ON, "transmission.machine_noise": 0.01, "transmission.seed": 3}
    whole = _path(upd).apply(x)
    p = _path(upd)
    parts = np.concatenate([p.apply(x[a:b]) for a, b in ((0, 7), (7, 5000), (5000, 20000))])
    assert np.array_equal(whole, parts)


def test_machine_noise_level():
    """White at machine_noise (m/s^2)/sqrt(Hz): rms = density sqrt(fs / 2) without modes."""
    path = _path({"transmission.machine_noise": 0.01})
    y = path.apply(np.zeros(200000))
    assert np.std(y) == pytest.approx(0.01 * np.sqrt(1e6), rel=0.01)


def _stream_signal(upd, splits, seconds=1.0):
    from bearing_sim_ros.config.scenario import scenario_from_flat
    from bearing_sim_ros.stream.sample_stream import SampleStream

    sc = scenario_from_flat({"defect.enabled": False, "daq_rate": 12000.0, **upd})
    st = SampleStream(sc.model, sc.daq, max_block_samples=sc.node.max_block_samples)
    target = int(round(seconds / sc.model.dt)) + st.lookahead_steps
    out, k = [], 0
    while st.sim.step_index < target:
        n = min(splits[k % len(splits)], target - st.sim.step_index)
        k += 1
        out += [b.rows["housing_accel"].astype(np.float64) for b in st.step(n)[0]]
    return np.concatenate(out)


def test_machine_vibration_modulated_once_per_revolution():
    """transmission.noise_modulation m: the machine's vibration n (1 + m cos theta_s) puts a
    line at 1X into the envelope (>= 10x the monitor's floor with m = 0.8; < 4x without),
    and any chunking still gives the same samples (the shaft angle comes with each chunk)."""
    from bearing_sim_ros.monitor.analysis import amplitude_spectrum, envelope
    from bearing_sim_ros.monitor.diagnosis import FaultFrequencies, envelope_floor, peak_near
    from bearing_sim_ros.physics.kinematics import kinematics

    base = {"transmission.machine_noise": 0.01, "transmission.seed": 2}
    kin = kinematics(1500.0, 32.94e-3, 8.7e-3, 7)
    fr = FaultFrequencies.of(kin)
    ratios = {}
    for m in (0.0, 0.8):
        x = _stream_signal({**base, "transmission.noise_modulation": m}, [40000], 2.0)
        fe, se = amplitude_spectrum(envelope(x, 12000.0, (2000.0, 5500.0)), 12000.0)
        ratios[m] = peak_near(fe, se, kin.shaft_hz)[1] / envelope_floor(fe, se, fr)
    assert ratios[0.8] >= 10 and ratios[0.0] < 4, ratios
    upd = {**base, "transmission.noise_modulation": 0.8}
    assert np.array_equal(_stream_signal(upd, [40000], 0.3), _stream_signal(upd, [7, 33333, 101],
                                                                              0.3))


def test_band_noise_density_at_its_centre_and_independent_of_machine_noise():
    """transmission.band_noise: white noise through 2 zeta w s / (s^2 + 2 zeta w s + w^2)
    at the sensor: its density at band_noise_hz is band_noise (Welch, +-10 %), its noise
    bandwidth pi zeta f_n (the power, +-10 %), and it is its own stream: the machine_noise
    samples are unchanged by it (to 1e-12)."""
    from scipy.signal import welch

    rate, d, f_n, zeta = 48000.0, 0.02, 4200.0, 0.03
    base = {"transmission.machine_noise": 0.003, "transmission.seed": 4}
    band = {**base, "transmission.band_noise": d, "transmission.band_noise_hz": f_n,
            "transmission.band_noise_damping": zeta}
    zeros = np.zeros(480000)
    y = _path(band, rate).apply(zeros)
    x = _path(base, rate).apply(zeros)
    only = y - x
    f, p = welch(only, rate, nperseg=8192)
    near = np.abs(f - f_n) < 30.0
    assert np.sqrt(np.mean(p[near])) == pytest.approx(d, rel=0.1)
    assert np.mean(only ** 2) == pytest.approx(d * d * np.pi * zeta * f_n, rel=0.1)
    assert f[np.argmax(p)] == pytest.approx(f_n, abs=30.0)
    y2 = _path({**band, "transmission.band_noise": 0.0}, rate).apply(zeros)
    assert np.allclose(y2, x, rtol=0, atol=1e-12)


@pytest.mark.parametrize("rate,fit_hz", [(48000.0, None), (125000.0, 6600.0)])
def test_band_noise_of_order_two_keeps_its_centre_and_drops_its_skirts(rate, fit_hz):
    """transmission.band_noise_order 2: the band-pass twice in cascade, R_n(s)^2, at the
    simulation's rate (the compiled biquads) and at a tap (the fitted sections, exact to
    fit_hz): the density at f_n is band_noise (Welch, +-10 %), the noise bandwidth half of
    order 1's, pi zeta f_n / 2 (the power, +-10 %), the skirt at 1.5 f_n (6.3 kHz) below
    order 1's by |R_n|^2 there (the continuous response, +-20 %), and any chunking gives
    the same samples; order 1's samples are those of the single section (the default)."""
    from scipy.signal import welch

    from bearing_sim_ros.daq.transmission import continuous

    d, f_n, zeta = 0.02, 4200.0, 0.03
    band = {"transmission.band_noise": d, "transmission.band_noise_hz": f_n,
            "transmission.band_noise_damping": zeta, "transmission.seed": 5}

    def path(order):
        cfg = DaqParameters().with_updates({**band, "transmission.band_noise_order": order})
        return TransmissionPath(cfg.transmission, rate, fit_hz)

    zeros = np.zeros(int(10 * rate))
    one, two = path(1).apply(zeros), path(2).apply(zeros)
    f, p1 = welch(one, rate, nperseg=int(rate / 4))
    _, p2 = welch(two, rate, nperseg=int(rate / 4))
    near = np.abs(f - f_n) < 20.0
    assert np.sqrt(np.mean(p2[near])) == pytest.approx(d, rel=0.1)
    assert np.mean(two ** 2) == pytest.approx(d * d * np.pi * zeta * f_n / 2, rel=0.1)
    assert np.mean(one ** 2) == pytest.approx(d * d * np.pi * zeta * f_n, rel=0.1)
    skirt = np.abs(f - 1.5 * f_n) < 200.0
    r2 = float(np.mean(np.abs(continuous(f_n, zeta, f[skirt], band=True)) ** 2))
    assert np.mean(p2[skirt]) / np.mean(p1[skirt]) == pytest.approx(r2, rel=0.2)
    p = path(2)
    cuts = (0, 7, 5000, 123457, zeros.size)
    parts = np.concatenate([p.apply(zeros[a:b]) for a, b in zip(cuts, cuts[1:])])
    assert np.array_equal(parts, two)
    default = TransmissionPath(DaqParameters().with_updates(band).transmission, rate, fit_hz)
    assert np.array_equal(default.apply(zeros), one)


# -- where the path runs (issue 27): a tap of the DAQ's cascade ---------------------------

CWRU = "config/cwru_6205_outer_race.yaml"


@pytest.mark.parametrize("daq_rate,tap", [(12000.0, 125000.0), (51200.0, 2e6 / 6),
                                          (25600.0, 2e6 / 12), (2e6, 2e6)])
def test_the_path_runs_at_a_tap_of_the_cascade(daq_rate, tap):
    """The CWRU scenario's path runs after the integer stages that keep TAP_MARGIN times
    its exact band (the DAQ's 0.55 fs, the modes, the noise band): 125 kHz for a 12 kHz
    DAQ, 333 kHz at 51.2 kHz; at 2 MHz there is none (the simulation's rate, its bilinear
    sections); the simulator hands the shaft angle of every stride-th step."""
    from bearing_sim_ros.config.scenario import load_scenario
    from bearing_sim_ros.stream.sample_stream import SampleStream

    sc = load_scenario([CWRU], [f"daq_rate={daq_rate}"])
    st = SampleStream(sc.model, sc.daq)
    assert st.virtual_daq.tap_rate == pytest.approx(tap)
    assert st.sim.shaft_angle_output == round(2e6 / tap)


@pytest.mark.parametrize("daq_rate", [640.0, 12000.0, 51200.0, 102400.0])
@pytest.mark.parametrize("band", [False, True])
def test_fitted_sections_equal_the_continuous_response(daq_rate, band):
    """A section at the tap (the mode's exact poles, FIT_TAPS fitted numerator taps) is
    within FIT_TOLERANCE (1e-5) of R(s) (or the band-pass) over what the DAQ keeps, relative
    to the response's peak, for modes of 1.2-8 kHz: measured 2e-7 for the CWRU mode at
    125 kHz."""
    from bearing_sim_ros.daq.resampler import Resampler
    from bearing_sim_ros.daq.transmission import (
        FIT_TOLERANCE,
        TAP_MARGIN,
        continuous,
        digital,
        fitted,
    )

    res = Resampler(2e6, daq_rate)
    for f0, zeta in ((3251.0, 0.0127), (1200.0, 0.05), (8000.0, 0.03)):
        need = max(0.55 * daq_rate, f0)
        k = res.tap_stages(TAP_MARGIN * need)
        rate = 2e6 / res.tap_decimation(k)
        b, a, dev = fitted(f0, zeta, rate, 0.55 * daq_rate, band)
        f = np.linspace(0.0, 0.55 * daq_rate, 3001)
        ref = continuous(f0, zeta, f, band)
        got = np.max(np.abs(digital(b, a, rate, f) - ref)) / np.max(np.abs(ref))
        assert got == pytest.approx(dev, rel=0.05, abs=1e-9)
        if k > 0:  # a tap below the simulation's rate: fitted, within the tolerance
            assert dev <= FIT_TOLERANCE, (f0, rate, dev)


def _housing(files, assignments, seconds=1.0, margin=None, monkeypatch=None):
    from bearing_sim_ros.config.scenario import load_scenario
    from bearing_sim_ros.daq import virtual_daq
    from bearing_sim_ros.stream.sample_stream import SampleStream

    if margin is not None:
        monkeypatch.setattr(virtual_daq, "TAP_MARGIN", margin)
    sc = load_scenario(files, assignments)
    st = SampleStream(sc.model, sc.daq)
    return np.concatenate([b.rows["housing_accel"].astype(np.float64)
                           for blocks, _ in st.run(seconds, 40000) for b in blocks])


@pytest.mark.parametrize("daq_rate", [12000.0, 51200.0])
def test_samples_at_the_tap_equal_those_of_the_simulation_rate(daq_rate, monkeypatch):
    """The CWRU outer race with its noises off, the path at the tap against the path at
    2 MHz (bilinear, before issue 27): after the first 16 ms within 3e-5 of the peak
    (measured 1.5-1.75e-5, of which 8.8e-6 is the bilinear sections' own deviation from
    R(s) at 2 MHz); the first 16 ms (200 samples at 12 kHz) differ by up to 6e-4, the
    start-up of a signal that begins at t = 0: the decimator before the tap drops its
    outputs before t = 0, which the path at 2 MHz sees as zeros. (Since the rotor's force
    reached the sink, 2026-12-21, the start-up lasts longer than 200 samples at 51.2 kHz,
    3.9 ms: 3.0e-5 there.)"""
    quiet = [f"daq_rate={daq_rate}", "transmission.machine_noise=0",
             "transmission.band_noise=0", "sensor.enabled=false"]
    tap = _housing([CWRU], quiet)
    ref = _housing([CWRU], quiet, margin=1e12, monkeypatch=monkeypatch)
    assert tap.shape == ref.shape
    d = np.abs(tap - ref)[int(round(0.016 * daq_rate)):]
    assert d.max() <= 3e-5 * np.abs(ref).max(), d.max() / np.abs(ref).max()


def test_noise_at_the_tap_has_the_density_it_had_at_2_mhz(monkeypatch):
    """The machine's vibration and the band noise drawn at the tap (125 kHz for 12 kHz) are
    a new realisation of the same process: the housing channel's power spectrum (the
    outer race with its impacts off, Welch over 4 s) within 10 % of the one drawn at 2 MHz
    in every 500 Hz band from 1 to 5 kHz, and the same kurtosis (+-0.1; 3.3 in both: the
    once-per-revolution modulation and the shaft's lines)."""
    from scipy.signal import welch
    from scipy.stats import kurtosis

    noisy = ["daq_rate=12000", "defect.enabled=false", "sensor.enabled=false"]
    tap = _housing([CWRU], noisy, seconds=4.0)
    ref = _housing([CWRU], noisy, seconds=4.0, margin=1e12, monkeypatch=monkeypatch)
    f, p_tap = welch(tap, 12000.0, nperseg=4096)
    _, p_ref = welch(ref, 12000.0, nperseg=4096)
    for lo in range(1000, 5000, 500):
        sel = (f >= lo) & (f < lo + 500)
        assert np.mean(p_tap[sel]) == pytest.approx(np.mean(p_ref[sel]), rel=0.1), lo
    assert kurtosis(tap, fisher=False) == pytest.approx(kurtosis(ref, fisher=False), abs=0.1)
