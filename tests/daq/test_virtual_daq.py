"""Virtual DAQ: aligned channels, exact stamps, sensor model, chunk invariance with the
simulator, parameter validation."""

import math

import numpy as np
import pytest

from bearing_sim_ros.daq.parameters import COMMON_RATES, DaqParameters
from bearing_sim_ros.daq.virtual_daq import VirtualDaq
from bearing_sim_ros.errors import ParameterError
from bearing_sim_ros.physics.parameters import ModelParameters
from bearing_sim_ros.physics.simulator import Simulator

DT = 5e-7


def run(daq_params, chunks, model=None):
    sim = Simulator(model or ModelParameters(), record="accel")
    daq = VirtualDaq(daq_params, DT)
    blocks = []
    for n in chunks:
        c = sim.step(n)
        blocks.append(daq.process(c.housing_accel, c.shaft_accel, c.n_lz))
    return blocks, daq


def cat(blocks, name):
    return np.concatenate([getattr(b, name) for b in blocks])


@pytest.mark.parametrize("rate", COMMON_RATES)
def test_blocks_are_contiguous_and_chunk_invariant(rate):
    p = DaqParameters(daq_rate=rate)
    one, _ = run(p, [60_000])
    many, daq = run(p, [7_001, 13, 20_000, 32_986])
    for b0, b1 in zip(many, many[1:]):
        assert b1.k0 == b0.k0 + len(b0)  # no gap, no duplicate
    for name in ("housing_accel", "shaft_accel", "n_lz"):
        np.testing.assert_array_equal(cat(one, name), cat(many, name))
    assert daq.n_out == daq.outputs_available(60_000)


def test_stamps_are_exact():
    blocks, _ = run(DaqParameters(daq_rate=51.2e3), [40_000] * 3)
    for b in blocks:
        assert b.t0 == b.k0 / 51200.0
    assert blocks[-1].times()[-1] == pytest.approx((blocks[-1].k0 + len(blocks[-1]) - 1) / 51200)


def test_n_lz_aligned_with_acceleration_at_2mhz():
    # at the simulator's own rate the DAQ is the identity: samples are the steps
    sim = Simulator(ModelParameters(), record="accel")
    c = sim.step(50_000)
    daq = VirtualDaq(DaqParameters(daq_rate=2e6), DT)
    b = daq.process(c.housing_accel, c.shaft_accel, c.n_lz)
    np.testing.assert_array_equal(b.housing_accel, c.housing_accel)
    np.testing.assert_array_equal(b.n_lz, c.n_lz)


def test_n_lz_is_the_step_nearest_each_sample():
    sim = Simulator(ModelParameters(), record="accel")
    c = sim.step(80_000)
    daq = VirtualDaq(DaqParameters(daq_rate=48e3), DT)
    b = daq.process(c.housing_accel, c.shaft_accel, c.n_lz)
    idx = np.floor((b.k0 + np.arange(len(b))) * (2e6 / 48e3) + 0.5).astype(int)
    np.testing.assert_array_equal(b.n_lz, c.n_lz[idx])


@pytest.mark.parametrize("rate", [639.0, 2.1e6])
def test_rate_out_of_range(rate):
    with pytest.raises(ParameterError, match=r"daq_rate.*\[640, 2e\+06\] Hz"):
        DaqParameters(daq_rate=rate)


def test_rate_above_simulation_rate():
    with pytest.raises(ParameterError, match="1/dt"):
        VirtualDaq(DaqParameters(daq_rate=2e6), 1e-6)


SENSOR = {"sensor.enabled": True, "sensor.seed": 42}


def test_sensor_noise_scales_with_sqrt_rate():
    rms = {}
    for rate in (12e3, 48e3):
        p = DaqParameters().with_updates({**SENSOR, "daq_rate": rate})
        daq = VirtualDaq(p, DT)
        zeros = np.zeros(2_000_000)
        b = daq.process(zeros, zeros, np.zeros(zeros.size, dtype=np.int8))
        rms[rate] = np.std(b.housing_accel)
    expected = 2.5e-4 * math.sqrt(12e3 / 2)
    assert rms[12e3] == pytest.approx(expected, rel=0.05)
    assert rms[48e3] / rms[12e3] == pytest.approx(2.0, rel=0.05)


def test_sensor_deterministic_and_chunk_invariant():
    p = DaqParameters().with_updates({**SENSOR, "daq_rate": 25.6e3})
    a, _ = run(p, [50_000])
    b, _ = run(p, [10_000, 25_000, 15_000])
    np.testing.assert_array_equal(cat(a, "housing_accel"), cat(b, "housing_accel"))
    other, _ = run(p.with_updates({"sensor.seed": 43}), [50_000])
    assert not np.array_equal(cat(a, "housing_accel"), cat(other, "housing_accel"))


def test_sensor_clipping_flagged_and_quantized():
    p = DaqParameters().with_updates({**SENSOR, "daq_rate": 2e6, "sensor.noise_density": 0.0,
                                      "sensor.adc_range": 0.5, "sensor.adc_bits": 12})
    daq = VirtualDaq(p, DT)
    a = np.array([0.0, 10.0, 48.0, 49.5, -60.0, 1000.0])
    b = daq.process(a, a, np.zeros(a.size, dtype=np.int8))
    lsb = 1.0 / 4096 / 0.0102  # volts per code over sensitivity, in m/s^2
    assert list(b.clipped) == [False, False, False, True, True, True]
    np.testing.assert_allclose(b.housing_accel[:3], np.round(a[:3] / lsb) * lsb, rtol=1e-12)
    assert b.housing_accel[5] == pytest.approx((0.5 - 1 / 4096) / 0.0102)
