# The default scenario on a grounded housing: Table 1's housing stiffness k_h = 1.451e10 N/m
# holds the housing on the frame and the 100 N come through the shaft, as in most machines;
# the housing's 16.6 kHz mode is the resonance an envelope analysis works on (docs/model.md).
bearing_sim:
  ros__parameters:
    formulation: grounded
    speed_rpm: 1500.0
    radial_load: 100.0
    defect:
      enabled: true
      angle_deg: 30.0
      length: 1.0e-3
      depth: 0.5e-3
      edge_radius: 1.0e-5
    contact:
      calibration: hertz
    daq_rate: 51200.0
    scenario: grounded_100N
