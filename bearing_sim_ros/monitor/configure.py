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


#: the monitor's parameters that are fault-type rules (monitor/diagnosis.Rules' fields)
RULE_PARAMETERS = ("line_outer", "line_inner", "line_ball", "confirm", "strong_outer",
                   "strong_inner", "strong_ball")


def rules_from(settings: MonitorSettings) -> Rules:
    """The fault-type decision rules of the monitor's parameters."""
    return Rules(**{f: getattr(settings, f) for f in RULE_PARAMETERS})


def analyzer_for(info: dict, settings: MonitorSettings | None = None, **kwargs
                 ) -> BlockAnalyzer:
    """An analyzer set up from a stream_info description (rate, BPFO, defect crossing), with
    the levels and fault-type rules of the monitor's ``settings`` (the node's parameters;
    None: the defaults)."""
    d = derive(from_flat(info["parameters"]))
    lead = max((f.crossing_time for f in d.faults), default=5e-4)
    return BlockAnalyzer(info["sample_rate_hz"], d.kin.bpfo, defect_lead=lead,
                         frequencies=FaultFrequencies.of(d.kin), **decision_options(settings),
                         **kwargs)


def decision_options(settings: MonitorSettings | None) -> dict:
    """BlockAnalyzer's ``thresholds`` and ``rules`` from the monitor's ``settings`` (None: the
    defaults)."""
    s = settings or MonitorSettings()
    return {"thresholds": thresholds_from(s), "rules": rules_from(s)}
