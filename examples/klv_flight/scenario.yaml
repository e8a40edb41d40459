# examples/klv_flight: an EO system's own recording of a calibration
# flight, simulated: the paper's five angles, today's instrument noise,
# the laser off on a third of the sightings, four lines and two orbits
# around one control point, 128 sightings (eocal simulate --raw --klv).
format: eocal-scenario/1
name: klv_flight_example
seed: 601
speed_mps: 60
turn_s: 60
truth_deg: { pos_yaw: 0.3, pos_pitch: -0.05, pos_roll: 0.2, gimbal_azimuth: -0.2, gimbal_pitch: 0.1 }
noise: { lat_deg: 2.7e-7, lon_deg: 3.8e-7, height_m: 0.05, roll_deg: 0.005, pitch_deg: 0.005,
         yaw_deg: 0.008, gimbal_azimuth_deg: 0.003, gimbal_pitch_deg: 0.003, range_m: 0.5 }
laser_off_fraction: 0.33
attitude:
  crab_deg:  { mean: 0.0, sigma: 1.0, correlation_s: 60 }
  roll_deg:  { mean: 0.0, sigma: 2.0, correlation_s: 20 }
  pitch_deg: { mean: 2.0, sigma: 1.0, correlation_s: 30 }
control_points:
  - { id: CP, lat_deg: 45.0, lon_deg: 10.0, height_m: 300, sigma_m: 0 }
segments:
  - { route: N, use: solve, target: CP, height_m: 3300, count: 16,
      line: { from: [45.027, 9.95], to: [45.027, 10.05], direction: forward } }
  - { route: S, use: solve, target: CP, height_m: 3300, count: 16,
      line: { from: [44.973, 9.95], to: [44.973, 10.05], direction: backward } }
  - { route: E, use: solve, target: CP, height_m: 3300, count: 16,
      line: { from: [44.96, 10.038], to: [45.04, 10.038], direction: forward } }
  - { route: W, use: solve, target: CP, height_m: 3300, count: 16,
      line: { from: [44.96, 9.962], to: [45.04, 9.962], direction: backward } }
  - { route: OR, use: solve, target: CP, height_m: 3300, count: 32,
      orbit: { centre: [45.0, 10.0], radius_m: 3000, direction: clockwise } }
  - { route: OL, use: solve, target: CP, height_m: 3300, count: 32,
      orbit: { centre: [45.0, 10.0], radius_m: 4000, direction: counterclockwise } }
