# A run-to-failure stream on a real machine's imperfections: the Table 2 outer-race defect
# growing linearly by 1 um/s (1 mm -> 4.6 mm in an hour, capped at 4.5 mm), 1.5 % cage slip,
# an unbalance of 10 g mm at 1X and a parallel misalignment of 0.1 mm at 2X, the sensor model
# on, and speed/load commands ramping at 500 rpm/s and 200 N/s.
bearing_sim:
  ros__parameters:
    speed_rpm: 1500.0
    radial_load: 100.0
    defect:
      enabled: true
      angle_deg: 0.0
    growth:
      law: linear
      rate: 1.0e-6
      max_length: 4.5e-3
      interval: 1.0
    slip:
      std: 0.015
      seed: 7
    forcing:
      unbalance: 1.0e-5
      misalignment: 1.0e-4
    ramp:
      speed_rate: 500.0
      load_rate: 200.0
    sensor:
      enabled: true
    daq_rate: 51200.0
    scenario: run_to_failure
