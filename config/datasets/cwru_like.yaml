# A CWRU-like labelled dataset (docs/dataset.md): the SKF 6205 of the CWRU rig, healthy and
# with outer-race, inner-race and ball faults of 0.007, 0.014 and 0.021 in, at three loads and
# two speeds, 1 s each at 12 kHz with the sensor model and 1 % cage slip; two repeats with
# their own noise and slip seeds.
#   .venv/bin/bearing-sim dataset config/datasets/cwru_like.yaml --out datasets/cwru_like
description: CWRU-like sweep (fault type x size x load x speed)
set:
  bearing.n_balls: 9
  bearing.ball_diameter: 7.94e-3
  bearing.pitch_diameter: 39.04e-3
  defect.angle_deg: 0.0          # the outer-race fault centred in the load zone (6:00)
  daq_rate: 12000.0
  sensor.enabled: true
  slip.std: 0.01
duration: 1.0
format: parquet
seed: 2026
repeats: 2
sweep:
  fault: [healthy, outer_race, inner_race, rolling_element]
  fault_size: [0.1778e-3, 0.3556e-3, 0.5334e-3]
  radial_load: [200.0, 400.0, 600.0]
  speed_rpm: [1730.0, 1797.0]
