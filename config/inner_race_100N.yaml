# Inner-race defect (docs/model.md "Inner race"): the paper's bearing at 1500 rpm and 100 N,
# the Table 2 defect size on the inner race, 0 deg from the load line at t = 0 (it turns with
# the shaft). Envelope spectrum: BPFI 110.6 Hz with sidebands at the shaft's 25 Hz.
bearing_sim:
  ros__parameters:
    speed_rpm: 1500.0
    radial_load: 100.0
    defect:
      enabled: false
    inner_defect:
      enabled: true
      angle_deg: 0.0
      length: 1.0e-3
      depth: 0.5e-3
      edge_radius: 1.0e-5
    daq_rate: 51200.0
    scenario: inner_race_100N
