# Several defects at once: two outer-race spalls (30 and 50 deg) and an inner-race defect,
# the paper's bearing at 1500 rpm and 100 N.
bearing_sim:
  ros__parameters:
    speed_rpm: 1500.0
    radial_load: 100.0
    defect:
      enabled: true
      angle_deg: 30.0
      count: 2
      spacing_deg: 20.0
    inner_defect:
      enabled: true
      angle_deg: 0.0
    daq_rate: 51200.0
    scenario: outer_and_inner_100N
