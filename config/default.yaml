# Default scenario: the paper's Table 1 bearing (SKF BB1B420204) at 1500 rpm and 100 N with the
# Table 2 outer-race defect (30 deg, a_d = 1 mm, r_d = 0.01 mm, depth 0.5 mm), contact constants
# computed from the geometry (Hertz), acquired at 51.2 kHz. Every model name: `bearing-sim params`;
# DAQ and node settings: docs/interfaces.md.
bearing_sim:
  ros__parameters:
    speed_rpm: 1500.0
    radial_load: 100.0
    dt: 5.0e-7
    defect:
      enabled: true
      angle_deg: 30.0
      length: 1.0e-3
      depth: 0.5e-3
      edge_radius: 1.0e-5
    contact:
      calibration: hertz
    daq_rate: 51200.0
    sensor:
      enabled: false
    chunk_period: 0.02
    scenario: default
