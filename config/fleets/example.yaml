# A fleet of virtual bearings in one process (bearing_fleet_node, docs/interfaces.md):
#   bearing_fleet_node --ros-args -p fleet_file:=config/fleets/example.yaml
# Each bearing is a bearing_sim scenario: parameter files (relative to this file), then
# single parameters. Its topics: /<name>/bearing_sim/accel, impacts, stream_info,
# speed_rpm_cmd, radial_load_cmd.
bearings:
  pump_de:
    params: [../default.yaml]
    set: {speed_rpm: 1480.0, daq_rate: 25600.0}
  pump_nde:
    params: [../inner_race_100N.yaml]
    set: {daq_rate: 25600.0}
  fan:
    set: {defect.enabled: false, speed_rpm: 2950.0, radial_load: 300.0, daq_rate: 12800.0}
