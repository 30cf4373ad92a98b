# Rolling-element defect (docs/model.md "Ball"): a 1 mm defect on ball 1 of the paper's
# bearing, 1500 rpm, 100 N. It strikes the outer and the inner race in turn: envelope line at
# 2 x BSF = 88.0 Hz with sidebands at the cage's 9.2 Hz, and the cage line itself.
bearing_sim:
  ros__parameters:
    speed_rpm: 1500.0
    radial_load: 100.0
    defect:
      enabled: false
    ball_defect:
      enabled: true
      ball: 1
      angle_deg: 90.0
      length: 1.0e-3
      depth: 0.5e-3
    daq_rate: 51200.0
    scenario: ball_defect_100N
