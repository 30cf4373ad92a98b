"""Settings of the three nodes (no rclpy here), declared like the model's parameters.

The simulator node's settings (:class:`NodeSettings`) are also read by the offline
commands, which cut the stream the same way; the recorder's and the monitor's are their
node parameters. Every field carries its default, unit, range and description, so the
nodes declare their ROS parameters from these classes and validate with them.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from .. import specs
from ..bag.options import COMPRESSIONS, BagOptions
from ..errors import BearingSimError, ParameterError
from ..specs import param as _p

_BAG = BagOptions()
_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.-]*")


def check_scenario_name(value: str) -> None:
    """A scenario names the default bag directory: a plain name, no path."""
    if not _NAME.fullmatch(value) or value in (".", ".."):
        raise ParameterError("scenario", value, "a plain name of letters, digits, '_', '-' and "
                             "'.' (it names the default bag directory bags/<scenario>_<time>)")


#: what a real-time node does behind the clock (NodeSettings.lag_policy, ros/channel.py)
LAG_POLICIES = ("catch_up", "skip")

#: the rclpy executors a simulator node can spin in (ros/runner.py)
EXECUTORS = ("events", "waitset")


def _executor_field():
    return _p("events", "The rclpy executor that spins the node: 'events' (rclpy's "
              "EventsExecutor, experimental in Jazzy: about 4 points of a core less at 2 MHz, "
              "docs/benchmarks.md) or 'waitset' (the wait-set executor of rclpy.spin_once)",
              "", choices=EXECUTORS)


@dataclass(frozen=True)
class NodeSettings:
    """How the bearing_sim node runs and cuts its stream: pacing, block size, QoS, time."""

    chunk_period: float = _p(0.02, "Simulated time per chunk (and timer period in real time)",
                             "s", 0.005, 0.2)
    max_block_samples: int = _p(20000, "Largest block per message (bigger chunks are split): "
                                "20000 samples = 200 KB, below Fast DDS's 512 KB shared-memory "
                                "segment", "", 100, 200000)
    time_mode: str = _p("realtime", "'realtime': paced by the node clock, stamps on it; "
                        "'fast': as fast as possible, stamps on the simulated timeline, "
                        "/clock published", "", choices=("realtime", "fast"))
    reliable: bool = _p(True, "Reliable QoS (lossless recording); false: sensor-data QoS "
                        "(best effort)", "")
    qos_depth: int = _p(0, "History depth of the block topic; 0: enough for 2 s of blocks",
                        "", 0, 100000)
    frame_id: str = _p("bearing_housing", "frame_id of every message", "")
    preview_rate: float = _p(0.0, "Rate of the plottable preview topics ~/preview/* "
                             "(geometry_msgs/Vector3Stamped, for Foxglove and PlotJuggler); "
                             "0: off", "Hz", 0.0, 5000.0)
    spectrum_period: float = _p(0.0, "Period of the spectra topics ~/spectrum and "
                                "~/envelope_spectrum (geometry_msgs/PolygonStamped: the "
                                "monitor's window, fault frequencies marked; "
                                "monitor/live_view.py); 0: off (the Foxglove server draws "
                                "them every 0.5 s while a client looks)", "s", 0.0, 60.0)
    foxglove_port: int = _p(0, "Port of the Foxglove WebSocket server (live/; needs the "
                            "extra 'live': foxglove-sdk); 0: no server", "", 0, 65535)
    foxglove_host: str = _p("127.0.0.1", "Address the Foxglove server binds to (the "
                            "loopback unless told otherwise)", "")
    scenario: str = _p("default", "Scenario name, reported in /diagnostics and stream_info", "")
    monitor_params: str = _p("", "A bearing_monitor parameter file (e.g. config/monitor/"
                             "cwru_6205.yaml) whose levels and fault-type rules the live "
                             "monitor of the Foxglove server uses, as the bearing_monitor node "
                             "and `bearing-sim analyze --monitor` do; '': the defaults", "")
    executor: str = _executor_field()
    lag_policy: str = _p("catch_up", "What the node does behind the clock (a machine too slow "
                         "for the scenario, a stall): 'catch_up' simulates every step it owes "
                         "as fast as it can (no sample dropped, stamps continuous, the lag "
                         "unbounded, on /diagnostics); 'skip' once the lag passes max_lag "
                         "starts a new segment at now (the gap in ~/stream_info and on "
                         "/diagnostics; docs/interfaces.md)", "", choices=LAG_POLICIES)
    max_lag: float = _p(0.5, "With lag_policy 'skip': the lag behind the clock beyond which "
                        "the stream skips ahead", "s", 0.01, 60.0)

    def __post_init__(self) -> None:
        specs.validate_ranges(self)
        check_scenario_name(self.scenario)
        if self.monitor_params:
            monitor_settings_of("monitor_params", [self.monitor_params])


#: NodeSettings and DAQ names that cannot change while the node runs (reason in the rejection)
READ_ONLY = {"dt": "the time step is fixed while running",
             "formulation": "the load path is fixed while running; restart the node",
             "daq_rate": "the DAQ rate is fixed while running; restart the node",
             "chunk_period": "fixed while running", "max_block_samples": "fixed while running",
             "time_mode": "fixed while running", "reliable": "QoS is fixed while running",
             "qos_depth": "QoS is fixed while running", "frame_id": "fixed while running",
             "preview_rate": "fixed while running",
             "executor": "the executor is chosen at start-up",
             "lag_policy": "fixed while running", "max_lag": "fixed while running",
             "spectrum_period": "fixed while running",
             "foxglove_port": "the server starts with the node",
             "foxglove_host": "the server starts with the node",
             "monitor_params": "read at start-up"}


@dataclass(frozen=True)
class RecorderSettings:
    """Parameters of the bearing_sim_recorder node."""

    out: str = _p("", "Bag directory; empty: bags/<scenario>_<YYYYmmdd_HHMMSS>. An existing "
                  "path is refused", "")
    source_node: str = _p("bearing_sim", "Record every topic this node publishes (found by "
                          "discovery), unless topics or regex is given", "")
    topics: tuple[str, ...] = _p(("",), "Topics to record instead of source_node's", "")
    regex: str = _p("", "Record every topic whose name matches this regular expression "
                    "(full match) instead of source_node's", "")
    compression: str = _p(_BAG.compression, "MCAP chunk compression", "", choices=COMPRESSIONS)
    compression_level: int = _p(_BAG.compression_level, "zstd (-5..22) or lz4 (0..16) level "
                                "of the chunks; 1: as rosbag2's MCAP writer; ignored with "
                                "none", "", -5, 22)
    chunk_size_kib: int = _p(_BAG.chunk_size // 1024, "MCAP chunk size", "KiB", 1, 1048576)
    split_size_mib: float = _p(_BAG.split_size / 2 ** 20, "Start a new file after this many "
                               "MiB; 0: no split", "MiB", 0.0, 1e7)
    split_duration: float = _p(_BAG.split_duration, "Start a new file after this many "
                               "seconds; 0: no split", "s", 0.0, 1e7)
    flush_interval: float = _p(_BAG.flush_interval, "Write the chunk in progress (and fsync it) "
                               "after this much time: what a kill -9 or a power cut can lose",
                               "s", 0.05, 3600.0)
    discovery_period: float = _p(0.5, "How often new topics are looked for", "s", 0.01, 60.0)
    scenario: str = _p("default", "Scenario name (bag name and custom_data)", "")

    def __post_init__(self) -> None:
        specs.validate_ranges(self)
        check_scenario_name(self.scenario)


@dataclass(frozen=True)
class FleetSettings:
    """Parameters of the bearing_fleet node (ros/fleet_node.py), read-only."""

    fleet_file: str = _p("", "Fleet file: the bearings, each a scenario (config/fleet.py, "
                         "config/fleets/example.yaml)", "")
    diagnostics_period: float = _p(1.0, "How often /diagnostics is published", "s", 0.05,
                                   60.0)
    executor: str = _executor_field()
    foxglove_port: int = _p(0, "Port of the fleet's Foxglove WebSocket server (every "
                            "bearing's channels and model parameters; needs the extra 'live'); "
                            "0: no server", "", 0, 65535)
    foxglove_host: str = _p("127.0.0.1", "Address the Foxglove server binds to", "")

    def __post_init__(self) -> None:
        specs.validate_ranges(self)


@dataclass(frozen=True)
class MonitorSettings:
    """Parameters of the bearing_monitor node (levels: docs/monitor.md)."""

    source: str = _p("/bearing_sim", "Namespace and name of the simulator node to analyse", "")
    window: float = _p(1.0, "Analysis window", "s", 0.01, 3600.0)
    publish_period: float = _p(0.5, "How often indicators and /diagnostics are published",
                               "s", 0.01, 3600.0)
    band_low: float = _p(0.0, "Envelope band low edge; 0 (with band_high 0): chosen by "
                         "spectral kurtosis", "Hz", 0.0, 1e7)
    band_high: float = _p(0.0, "Envelope band high edge; 0: chosen by spectral kurtosis",
                          "Hz", 0.0, 1e7)
    spectral_kurtosis: bool = _p(True, "Choose the envelope band by spectral kurtosis "
                                 "(else 10 x BPFO to 0.45 fs)", "")
    kurtosis_warn: float = _p(5.0, "WARN at kurtosis >=", "", 0.0, 1e9)
    kurtosis_error: float = _p(10.0, "ERROR at kurtosis >=", "", 0.0, 1e9)
    crest_warn: float = _p(6.0, "WARN at crest factor >=", "", 0.0, 1e9)
    crest_error: float = _p(10.0, "ERROR at crest factor >=", "", 0.0, 1e9)
    envelope_warn: float = _p(0.1, "WARN at envelope amplitude at 1X BPFO >=", "m/s^2",
                              0.0, 1e9)
    envelope_error: float = _p(0.5, "ERROR at envelope amplitude at 1X BPFO >=", "m/s^2",
                               0.0, 1e9)
    line_outer: float = _p(100.0, "Fault type: BPFO line over the envelope floor that names an "
                           "outer-race fault (monitor/diagnosis.py; a machine's own from its "
                           "simulated dataset: benchmarks/monitor_rules.py)", "", 1.0, 1e6,
                           source="docs/monitor.md")
    line_inner: float = _p(6.0, "Fault type: BPFI line over the envelope floor that names an "
                           "inner-race fault", "", 1.0, 1e6, source="docs/monitor.md")
    line_ball: float = _p(6.0, "Fault type: 2 x BSF line over the envelope floor that names a "
                          "rolling-element fault", "", 1.0, 1e6, source="docs/monitor.md")
    confirm: float = _p(3.0, "Fault type: a harmonic or sideband over the floor that confirms "
                        "the first line", "", 1.0, 1e6, source="docs/monitor.md")
    strong_outer: float = _p(30.0, "Fault type: an outer-race call is strong evidence from this "
                             "BPFO line over the floor (weak below)", "", 1.0, 1e6,
                             source="docs/monitor.md")
    strong_inner: float = _p(30.0, "Fault type: an inner-race call is strong evidence from this "
                             "BPFI line over the floor", "", 1.0, 1e6, source="docs/monitor.md")
    strong_ball: float = _p(30.0, "Fault type: a rolling-element call is strong evidence from "
                            "this 2 x BSF line over the floor", "", 1.0, 1e6,
                            source="docs/monitor.md")

    def __post_init__(self) -> None:
        specs.validate_ranges(self)

    @property
    def band(self) -> tuple[float, float] | None:
        """The fixed envelope band, or None (spectral kurtosis chooses)."""
        return ((self.band_low, self.band_high)
                if self.band_high > self.band_low > 0 else None)


def monitor_settings_of(field: str, files: list[str]) -> "MonitorSettings":
    """The monitor's settings from parameter ``files`` (their bearing_monitor sections; the
    defaults where they say nothing). A file that cannot be read, or a value the monitor
    node would refuse, raises ParameterError naming ``field`` (the option or parameter that
    gave the files)."""
    from .files import read_parameter_files

    try:
        return specs.from_flat(read_parameter_files(files, node="bearing_monitor"),
                               MonitorSettings)
    except BearingSimError as e:
        raise ParameterError(field, " ".join(files), "bearing_monitor parameter files the "
                             "monitor node accepts", str(e)) from e
