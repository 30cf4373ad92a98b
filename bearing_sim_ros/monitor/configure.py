"""Set the monitor up from a stream's description (rate, BPFO, fault crossing time):
shared by the bearing_monitor node and ``bearing-sim analyze``."""

from __future__ import annotations

from ..config.settings import MonitorSettings
from ..physics.derived import derive
from ..physics.parameters import from_flat
from .analysis import BlockAnalyzer, Thresholds
from .diagnosis import FaultFrequencies, Rules


def thresholds_from(settings: MonitorSettings) -> Thresholds:
    s = settings
    return Thresholds((s.kurtosis_warn, s.kurtosis_error), (s.crest_warn, s.crest_error),
                      (s.envelope_warn, s.envelope_error))


def rules_from(settings: MonitorSettings) -> Rules:
    """The fault-type decision rules of the monitor's parameters."""
    s = settings
    return Rules.of(s.line_outer, s.line_inner, s.line_ball, s.confirm, s.strong_outer,
                    s.strong_inner, s.strong_ball)


def analyzer_for(info: dict, settings: MonitorSettings | None = None, **kwargs
                 ) -> BlockAnalyzer:
    """An analyzer set up from a stream_info description (rate, BPFO, defect crossing), with
    the levels and fault-type rules of the monitor's ``settings`` (the node's parameters;
    None: the defaults)."""
    d = derive(from_flat(info["parameters"]))
    lead = max((f.crossing_time for f in d.faults), default=5e-4)
    s = settings or MonitorSettings()
    return BlockAnalyzer(info["sample_rate_hz"], d.kin.bpfo, defect_lead=lead,
                         frequencies=FaultFrequencies.of(d.kin), thresholds=thresholds_from(s),
                         rules=rules_from(s), **kwargs)
