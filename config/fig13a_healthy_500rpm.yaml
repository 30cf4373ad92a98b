# Fig. 13a: healthy bearing, 500 rpm, 1000 N.
# Uses the 'paper' contact calibration, which reproduces the N_LZ switch of Fig. 10c
# (docs/validation.md); set contact.calibration: hertz for constants from the geometry.
bearing_sim:
  ros__parameters:
    speed_rpm: 500.0
    radial_load: 1000.0
    defect:
      enabled: false
      angle_deg: 30.0
      length: 1.0e-3
      depth: 0.5e-3
      edge_radius: 1.0e-5
    contact:
      calibration: paper
    bearing:
      ball_mass: 0.0027   # Table 1
    daq_rate: 51200.0
    scenario: fig13a_healthy_500rpm
