# The CWRU drive-end bearing (SKF 6205-2RS, 9 balls, 7.94 mm, pitch 39.04 mm) at 1797 rpm, a
# 0.007 in ball fault (12 kHz), with the shared parameters identified from the rig's four
# records (benchmarks/cwru_identify.py; docs/validation.md "A real machine": the procedure,
# the side-by-side table and what does not match). The shared block is the same in all four
# cwru_6205_*.yaml (tested); only the fault differs. The records: ../shared/data/cwru/.
bearing_sim:
  ros__parameters:
    speed_rpm: 1797.0
    radial_load: 50.0
    bearing:
      n_balls: 9
      ball_diameter: 0.00794
      pitch_diameter: 0.03904
      clearance: -5.0e-06
      # ten times a real ball set's (ISO 3290-1: G10-G28 lots span 0.5-1.4 um): it stands in
      # for impulsiveness the model lacks (docs/validation.md, the ball set's own lines)
      ball_size_spread: 3.5e-06
    structure:
      cross_axis: 0.75
    slip:
      # the cage speed a new random value every 1 ms: each impact interval varies by about
      # 0.33 % at BPFO (1 % / sqrt(9.3 ms / 1 ms)), the random slip of Randall & Antoni
      # (2011, Sec. 2.1: 1-2 %), identified on the fourteen records (std 0.005-0.03 tried;
      # 0.02 and 0.03 lose the 0.007 in outer race's 1X line; docs/validation.md, random
      # slip); 0.1 % held for 0.1 s before 2026-12-21
      std: 0.01
      correlation_time: 0.001
    forcing:
      unbalance: 6.1e-4
      bearing_share: 0.5
    sensor:
      enabled: true
    transmission:
      direct: 0.0
      mode1_hz: 3251.0
      # one mode between the records' two (2.5-2.9 and 3.45-3.6 kHz), with the damping of
      # the upper one (0.006-0.026 at 6:00 and 12:00, fitted on the fault's comb); their
      # rings fall fast because the two modes beat (docs/validation.md, the path's modes)
      mode1_damping: 0.0127
      mode1_participation: 0.183
      machine_noise: 0.000554
      noise_modulation: 0.2
      # the normal record's four lines at 4.0-4.4 kHz (electrical, that record's own) as
      # broadband noise: 6x every record's floor there (docs/validation.md, as above)
      band_noise: 0.0423
      # the modes' motion relative to the housing, the form this block was identified
      # with; the default, an accelerometer's absolute reading, and the blocks identified
      # with it: docs/validation.md, "The sensor reads the structure's absolute motion"
      mode_reading: relative
    daq_rate: 12000.0
    defect:
      enabled: false
    ball_defect:
      enabled: true
      length: 0.0001778
      depth: 0.0002794
      # the fault's own behaviour (docs/model.md, ball; docs/validation.md): its spin axis
      # wanders (no source for the time: 0.3-3 s give the same figures), and the damaged
      # ball rolls rough, the density identified from the record's rms
      axis_sweep: 1.0
      roughness: 0.0175
    scenario: cwru_6205_ball
