"""The sample stream: simulator + virtual DAQ -> stamped tables, shared by the node and
the offline bag generator so that both produce the same messages.

A block of DAQ samples is stamped with the acquisition time of its first sample, an impact
with the instant its contact starts. Stamps follow the segment rule of docs/interfaces.md.
"""

from __future__ import annotations

from fractions import Fraction
from typing import Iterator

from ..config.settings import NodeSettings
from ..daq.parameters import DaqParameters
from ..daq.virtual_daq import VirtualDaq
from ..physics.parameters import ModelParameters
from ..physics.simulator import Simulator
from . import contract
from .preview import Preview, PreviewTables, impact_preview
from .tables import Table, block_rows, impact_row, sample_offset_ns

_NODE = NodeSettings()  # the defaults of the node's settings, one source


class SampleStream:
    """Runs the model through the DAQ and cuts the result into stamped tables."""

    def __init__(self, model: ModelParameters, daq: DaqParameters, *,
                 max_block_samples: int = _NODE.max_block_samples, origin_ns: int = 0,
                 preview_rate: float = 0.0) -> None:
        self.model_params, self.daq_params = model, daq
        self.max_block_samples = max_block_samples
        self.sim = Simulator(model, record="accel")
        self.virtual_daq = VirtualDaq(daq, model.dt)
        self.sim.shaft_angle_output = (self.virtual_daq.shaft_angle_stride
                                       if self.virtual_daq.needs_shaft_angle else 0)
        self.sim.cage_angle_output = False  # the DAQ and the tables do not read it
        self.rate: Fraction = self.virtual_daq.rate
        #: the plottable preview (stream/preview.py), None when off; the tables of the last
        #: step are in :attr:`last_preview`
        self.preview = Preview(self.rate, preview_rate) if preview_rate > 0 else None
        self.last_preview = PreviewTables([], [], [])
        self.segment = 0
        #: segments a real-time node started by skipping ahead (NodeSettings.lag_policy
        #: 'skip'), the stamps they left out in all (s), and the last one's gap: {segment,
        #: from_ns, to_ns, gap_s, lag_s}
        self.gaps, self.skipped_s = 0, 0.0
        self.last_gap: dict | None = None
        self.start_segment(origin_ns)

    def set_preview(self, preview_rate: float) -> None:
        """Start (rate > 0: from the next block on, its intervals on the absolute sample
        index as always) or stop the preview."""
        if preview_rate <= 0:
            self.preview = None
        elif self.preview is None or self.preview.rate_hz != preview_rate:
            self.preview = Preview(self.rate, preview_rate)
        self.last_preview = PreviewTables([], [], [])

    @property
    def lookahead_steps(self) -> int:
        return self.virtual_daq.lookahead_steps

    def start_segment(self, origin_ns: int) -> None:
        """From now on, the next DAQ sample is stamped ``origin_ns``."""
        self.segment += 1
        if self.preview is not None:
            self.preview.restart()
        self.seg_k0 = self.virtual_daq.n_out
        self.seg_step0 = self.sim.step_index
        self.seg_t_sim = self.sim.time
        self.origin_ns = origin_ns
        self.params_since_t = self.sim.time  # the parameters in force since (simulated s)

    def skip_ahead(self, origin_ns: int, lag_s: float) -> None:
        """A new segment whose next sample is stamped ``origin_ns`` (now), the stamps of the
        samples owed meanwhile never published: the gap, counted and described for
        stream_info. The physics carries on from its state (no step skipped: a jump of
        the state would ring the structure as a false impact)."""
        from_ns = self.stamp_ns(self.virtual_daq.n_out)
        self.start_segment(origin_ns)
        self.gaps += 1
        self.last_gap = {"segment": self.segment, "from_ns": from_ns, "to_ns": origin_ns,
                         "gap_s": (origin_ns - from_ns) * 1e-9, "lag_s": lag_s}
        self.skipped_s += self.last_gap["gap_s"]

    def reset(self, origin_ns: int) -> None:
        """t = 0, the DAQ empty, the gaps forgotten: a new segment at ``origin_ns``."""
        self.gaps, self.skipped_s, self.last_gap = 0, 0.0, None
        self.sim.reset()
        self.virtual_daq = VirtualDaq(self.daq_params, self.model_params.dt)
        self.start_segment(origin_ns)

    def update(self, model: ModelParameters) -> None:
        self.model_params = model
        self.sim.update(model)
        self.params_since_t = self.sim.time

    def warm(self) -> None:
        """Load the compiled kernels of the simulator and the DAQ (numba reads them from its
        cache at their first call: 20-40 ms in all), so that the first chunk on a clock does
        not spend that time; nothing changes."""
        self.sim.warm()
        self.virtual_daq.warm()

    def stamp_ns(self, k: int) -> int:
        return self.origin_ns + sample_offset_ns(k - self.seg_k0, self.rate)

    def published_time(self) -> float:
        """Simulated time up to which samples have come out (s)."""
        return self.seg_t_sim + (self.virtual_daq.n_out - self.seg_k0) / float(self.rate)

    def step(self, n: int) -> tuple[list[Table], list[Table]]:
        """Simulate n steps: (sample blocks, impacts) that became complete."""
        return self.deliver(self.sim.step(n))

    def deliver(self, chunk) -> tuple[list[Table], list[Table]]:
        """The DAQ and the tables of the simulator's next chunk (``sim.step``'s output, in
        order): (sample blocks, impacts) that became complete."""
        block = self.virtual_daq.process(chunk.housing_accel, chunk.shaft_accel, chunk.n_lz,
                                         chunk.shaft_angle)
        blocks, starts = [], []  # starts: each block's first sample within the segment
        for start in range(0, len(block), self.max_block_samples):
            stop = min(len(block), start + self.max_block_samples)
            rows = block_rows(block.housing_accel[start:stop], block.shaft_accel[start:stop],
                              block.n_lz[start:stop], block.clipped[start:stop])
            blocks.append(Table(self.stamp_ns(block.k0 + start), rows))
            starts.append(block.k0 + start - self.seg_k0)
        imp = chunk.impacts
        impacts = [Table(self.origin_ns + int(round((imp.t[i] - self.seg_t_sim) * 1e9)),
                         impact_row(imp.ball[i], imp.force[i], imp.x_cmax[i], imp.velocity[i],
                                    imp.duration[i]))
                   for i in range(len(imp))]
        if self.preview is not None:
            accel, peak = self.preview.blocks(blocks, self.origin_ns, starts)
            self.last_preview = PreviewTables(accel, peak, impact_preview(impacts))
        return blocks, impacts

    def run(self, duration: float, chunk_steps: int
            ) -> Iterator[tuple[list[Table], list[Table]]]:
        """:meth:`step` in chunks of ``chunk_steps`` until every sample of ``duration``
        seconds has come out (the DAQ's look-ahead included): the offline loop of bags,
        datasets and comparisons."""
        for chunk in self.chunks(duration, chunk_steps):
            yield self.deliver(chunk)

    def chunks(self, duration: float, chunk_steps: int) -> Iterator:
        """The simulator's chunks of :meth:`run` (for :meth:`deliver`, which may run in
        another thread, in order)."""
        target = int(round(duration / self.model_params.dt)) + self.lookahead_steps
        while self.sim.step_index < target:
            yield self.sim.step(min(chunk_steps, target - self.sim.step_index))

    def info(self, frame_id: str, extra: dict) -> str:
        """JSON text of ~/stream_info for the current segment (contract.INFO_KEYS)."""
        rate = self.rate
        return contract.info_text({
            "sample_rate_hz": float(rate),
            "sample_rate_exact": f"{rate.numerator}/{rate.denominator}",
            "segment": self.segment,
            "segment_origin_ns": self.origin_ns,
            "segment_first_sample": self.seg_k0,
            "gaps": self.gaps,
            "last_gap": self.last_gap,
            "stamp_rule": contract.STAMP_RULE,
            "max_block_samples": self.max_block_samples,
            "frame_id": frame_id,
            "channels": {n: {"dtype": c, "unit": u} for n, c, u in contract.BLOCK_FIELDS},
            "impact_fields": {n: {"dtype": c, "unit": u} for n, c, u in contract.IMPACT_FIELDS},
            "parameters": self.model_params.to_flat(),
            # the stamp of the instant these parameters took effect (the segment's start
            # or the change's step), on the samples' clock
            "parameters_since_ns": self.origin_ns + int(round(
                (self.params_since_t - self.seg_t_sim) * 1e9)),
            "daq": self.daq_params.to_flat(),
            **extra,
        })
