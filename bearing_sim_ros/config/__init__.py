"""Configuration without ROS: parameter files, node settings, scenarios.

- ``files``: ROS 2 parameter files read as flat dotted names;
- ``settings``: the settings of the simulator, recorder and monitor nodes;
- ``scenario``: Scenario(model, daq, node) and load_scenario(files, assignments).
"""

from .files import flatten, parse_assignment, read_parameter_file, read_parameter_files
from .scenario import GROUPS, Scenario, all_entries, load_scenario, scenario_from_flat
from .settings import READ_ONLY, MonitorSettings, NodeSettings, RecorderSettings

__all__ = ["GROUPS", "READ_ONLY", "MonitorSettings", "NodeSettings", "RecorderSettings",
           "Scenario", "all_entries", "flatten", "load_scenario", "parse_assignment",
           "read_parameter_file", "read_parameter_files", "scenario_from_flat"]
