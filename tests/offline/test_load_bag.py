"""The public loader: every channel and sample of a bag, segments, gaps, block iteration."""

import numpy as np

from bearing_sim_ros import iter_blocks, load_bag
from bearing_sim_ros.bag import cdr
from bearing_sim_ros.bag.writer import BagWriter
from bearing_sim_ros.cli import main
from bearing_sim_ros.daq.parameters import DaqParameters
from bearing_sim_ros.offline.record import ACCEL, IMPACTS, INFO, encode_table, topics
from bearing_sim_ros.physics.parameters import ModelParameters
from bearing_sim_ros.stream.sample_stream import SampleStream


def test_every_sample_of_every_channel_past_4_million(tmp_path):
    # 2.2 s at 2 MHz: 4.4 M samples (the summary reader keeps only the first 4 M)
    bag = tmp_path / "big"
    assert main(["record", "--duration", "2.2", "--set", "daq_rate=2000000", "--set",
                 "sensor.enabled=true", "--out", str(bag)]) == 0
    rec = load_bag(bag)
    assert len(rec) == 4_400_000 == rec.shaft_accel.size == rec.clipped.size == rec.n_lz.size
    assert rec.rate == 2e6 and rec.gaps == [] and len(rec.segments) == 1
    np.testing.assert_allclose(np.diff(rec.t[:5]), 5e-7, rtol=0, atol=1e-9)
    assert len(rec.impacts) == len(rec.impact_stamps_ns) > 100
    assert set(rec.impacts.dtype.names) == {"ball", "force", "x_cmax", "velocity", "duration"}
    blocks = list(iter_blocks(bag))
    assert sum(len(b.rows) for b in blocks) == len(rec)
    np.testing.assert_array_equal(np.concatenate([b.rows["shaft_accel"] for b in blocks]),
                                  rec.shaft_accel)


def test_gaps_inside_a_segment_are_reported(tmp_path):
    stream = SampleStream(ModelParameters(), DaqParameters(daq_rate=12000.0))
    bag = tmp_path / "gap"
    with BagWriter(bag) as w:
        for t in topics(10):
            w.add_topic(t)
        w.write(INFO, cdr.encode_string(stream.info("f", {"scenario": "default",
                                                          "time_mode": "fast"})), 0, 0)
        n = 0
        for _ in range(10):
            blocks, impacts = stream.step(40000)
            for b in blocks:
                n += 1
                if n != 4:  # drop the fourth block
                    w.write(ACCEL, encode_table(b, "f"), b.stamp_ns, b.stamp_ns)
            for i in impacts:
                w.write(IMPACTS, encode_table(i, "f"), i.stamp_ns, i.stamp_ns)
    rec = load_bag(bag)
    assert len(rec.gaps) == 1 and rec.gaps[0][1] == 240  # one 20 ms block at 12 kHz
