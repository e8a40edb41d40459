format: eocal-truth/2
parameters_deg:
  pos_yaw: 0.3
  pos_pitch: -0.05
  pos_roll: 0.2
  gimbal_azimuth: -0.2
  gimbal_pitch: 0.1
terms:
  gimbal_pitch_index: 0
  gimbal_collimation: 0
  gimbal_axis_tilt: 0
  range_bias_m: 0
  range_scale_ppm: 0
  lever_arm_x_m: 0
  lever_arm_y_m: 0
  lever_arm_z_m: 0
  time_offset_s: 0
noise: {lat_deg: 2.7e-07, lon_deg: 3.8e-07, height_m: 0.05, roll_deg: 0.005, pitch_deg: 0.005, yaw_deg: 0.008, gimbal_azimuth_deg: 0.003, gimbal_pitch_deg: 0.003, range_m: 0.5}
scenario: klv_flight_example
scenario_file: examples/klv_flight/scenario.yaml
seed: 601
sightings: 128
solve_routes:
  - E
  - N
  - OL
  - OR
  - S
  - W
dropped_by_gimbal_limits: 0
outliers:
  fraction: 0
  lines:
    []
control_points:
  - id: CP
    lat_deg: 45
    lon_deg: 10
    height_m: 300
    survey_error_east_m: 0
    survey_error_north_m: 0
    survey_error_up_m: 0
raw_logs:
  trajectory: trajectory.csv
  trajectory_rate_hz: 20
  trajectory_records: 26331
  events: events.csv
  noise: raw_noise.yaml
  event_time: sighting time_s - time_offset_s (the POS state at an event's stamp is the latency's earlier one)
  trajectory_noise: "none: the true state (the events carry the gimbal's and the laser's noise and outliers)"
klv:
  raw: flight.klv
  transport_stream: flight.ts
  packets: 128
  time: MISP time (ST 0603) of the event's stamp, GPS week 2400
  pose: as the POS reports it (the measurement row's); pitch and roll in the full-range tags 90 and 91
eocal_version: 0.1.0
