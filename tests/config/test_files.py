"""config.files.update_parameter_file: values set in a parameter file in place, its
comments, order and other sections kept; a layout it cannot edit leaves the file as it was."""

from collections import Counter

import pytest

from bearing_sim_ros.config.files import read_parameter_file, update_parameter_file
from bearing_sim_ros.errors import ConfigFileError

TEXT = """# a scenario: its comment stays
bearing_sim:
  ros__parameters:
    radial_load: 200.0   # the rig's load
    transmission:
      # the structure
      mode1_hz: 3350.0
      machine_noise: 0.005
    ball_defect:
      enabled: true
      # the fault's own behaviour
      axis_sweep: 1.0
    scenario: demo
other_node:
  ros__parameters:
    radial_load: 5.0
"""


def test_values_change_in_place_and_comments_stay(tmp_path):
    p = tmp_path / "s.yaml"
    p.write_text(TEXT)
    update_parameter_file(p, {"radial_load": 50.0, "transmission.mode1_hz": 3251.0,
                              "transmission.band_noise": 0.0423,
                              "forcing.unbalance": 6.1e-4, "ball_defect.axis_sweep": 0.3})
    text = p.read_text()
    for kept in ("# a scenario: its comment stays", "# the structure",
                 "# the fault's own behaviour", "radial_load: 50.0   # the rig's load",
                 "other_node:", "    radial_load: 5.0"):
        assert kept in text
    flat = read_parameter_file(p)
    assert flat["radial_load"] == 50.0 and flat["transmission.mode1_hz"] == 3251.0
    assert flat["transmission.band_noise"] == 0.0423  # added under its group
    assert flat["transmission.machine_noise"] == 0.005
    assert flat["forcing.unbalance"] == 6.1e-4        # a new group
    assert flat["ball_defect.axis_sweep"] == 0.3 and flat["scenario"] == "demo"
    assert read_parameter_file(p, node="other_node")["radial_load"] == 5.0
    lines = text.splitlines()
    assert lines.index("      band_noise: 0.0423") == lines.index("      machine_noise: 0.005") + 1
    # nothing else changed: the three rewritten lines and the three added
    gone = Counter(TEXT.splitlines()) - Counter(lines)
    new = Counter(lines) - Counter(TEXT.splitlines())
    assert set(gone) == {"    radial_load: 200.0   # the rig's load", "      mode1_hz: 3350.0",
                         "      axis_sweep: 1.0"}
    assert set(new) == {"    radial_load: 50.0   # the rig's load", "      mode1_hz: 3251.0",
                        "      axis_sweep: 0.3", "      band_noise: 0.0423", "    forcing:",
                        "      unbalance: 0.00061"}


def test_a_layout_it_cannot_edit_leaves_the_file_as_it_was(tmp_path):
    p = tmp_path / "flow.yaml"
    flow = "bearing_sim: {ros__parameters: {radial_load: 200.0}}\n"
    p.write_text(flow)
    with pytest.raises(ConfigFileError, match="flow.yaml"):
        update_parameter_file(p, {"radial_load": 50.0})
    assert p.read_text() == flow
    assert not list(tmp_path.glob("*.tmp"))
