# The calibrated CWRU rig (config/cwru_6205_*.yaml: one machine block) as a labelled dataset
# for the sim-to-real benchmark (benchmarks/sim_to_real.py; issue 26, item 4): healthy and the
# three fault types at the three sizes of the rig's records, the outer-race fault at 6:00,
# 3:00 and 12:00 (0, 90 and 180 deg from the load line), at the rig's four speeds (0-3 hp of
# motor load), two repeats with their own noise, slip, machine-vibration and ball seeds.
#   .venv/bin/bearing-sim dataset config/datasets/cwru_sim_to_real.yaml --out datasets/s2r
description: CWRU rig, calibrated (fault type x size x location x speed)
base: ../cwru_6205_normal.yaml
set:
  daq_rate: 12000.0              # the rig's fault records' rate
  defect.depth: 0.2794e-3        # EDM depth 0.011 in, every fault (README of the data)
  inner_defect.depth: 0.2794e-3
  ball_defect.depth: 0.2794e-3
  ball_defect.axis_sweep: 1.0    # as config/cwru_6205_ball.yaml
  ball_defect.roughness: 0.0175
duration: 2.0
format: parquet
seed: 2026
repeats: 2
sweep:
  fault: [healthy, outer_race, inner_race, rolling_element]
  fault_size: [0.1778e-3, 0.3556e-3, 0.5334e-3]
  defect.angle_deg: [0.0, 90.0, 180.0]
  speed_rpm: [1730.0, 1750.0, 1772.0, 1797.0]
