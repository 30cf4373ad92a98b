# The reference monitor's fault-type rules for the CWRU rig (SKF 6205 at 1730-1797
# rpm), set on the simulated dataset of config/datasets/cwru_sim_to_real.yaml alone
# by benchmarks/monitor_rules.py (bearing_sim_ros/monitor/tuning.py: the naming
# thresholds of best balanced accuracy on its windows; a call is strong evidence above
# every ratio with which a simulated window was named a wrong fault), 2026-12-20.
# For the bearing_monitor node (--params-file) and `bearing-sim analyze --monitor`;
# the thresholds are for windows of this length.
bearing_monitor:
  ros__parameters:
    window: 1
    line_outer: 5
    line_inner: 7
    line_ball: 4
    confirm: 3
    strong_outer: 51
    strong_inner: 7.3
    strong_ball: 5.6
