# A calibration flight with today's instruments (examples/noise_modern.yaml)
# and the systematic errors that then dominate: a 45 ms POS latency, a 1.8 m
# laser range bias and an unmeasured lever arm, beside the paper's five
# angles. It is flown so that every one of them is determined
# (calib/README.md, "what to fly"): lines on both sides of the points in
# four headings, at two speeds (latency against the lever arm's x) and two
# heights (range bias against scale and the lever arm's z), and an orbit
# each way (the azimuth swept, the body banked). Three more lines, flown
# later, are held out for validation. The demo (scripts/demo.sh) calibrates
# it for the five angles, shows the model check naming what is missing, and
# lets --estimate auto find the terms.
format: eocal-scenario/1
name: modern_flight
seed: 2026
speed_mps: 60
turn_s: 90

truth_deg: { pos_yaw: 0.206, pos_pitch: -0.198, pos_roll: -0.098, gimbal_azimuth: 0.061, gimbal_pitch: 0.097 }
truth_terms: { time_offset_s: 0.045, range_bias_m: 1.8, lever_arm_x_m: 0.45, lever_arm_z_m: 0.30 }   # the gimbal on the centreline: lever_arm_y_m 0

noise: { lat_deg: 2.7e-7, lon_deg: 3.8e-7, height_m: 0.05, roll_deg: 0.005, pitch_deg: 0.005,
         yaw_deg: 0.008, gimbal_azimuth_deg: 0.003, gimbal_pitch_deg: 0.003, range_m: 0.5 }

gimbal_limits: { pitch_min_deg: 0, pitch_max_deg: 110 }

# An autopilot holding lines and turns: the POS reports this wander.
attitude:
  crab_deg:  { mean: 0.0, sigma: 1.0, correlation_s: 60 }
  roll_deg:  { mean: 0.0, sigma: 1.0, correlation_s: 20 }
  pitch_deg: { mean: 1.5, sigma: 0.5, correlation_s: 30 }

# Three surveyed points 1 km apart (the paper's test site in north-east China).
control_points:
  - { id: A, lat_deg: 44.9517639, lon_deg: 124.5797389, height_m: 155, sigma_m: 0.02 }
  - { id: B, lat_deg: 44.9607639, lon_deg: 124.5797389, height_m: 160, sigma_m: 0.02 }
  - { id: C, lat_deg: 44.9562639, lon_deg: 124.5924389, height_m: 150, sigma_m: 0.02 }

segments:
  # North and south of A, both ways, at 40 and 80 m/s, 2.5 and 4.5 km up.
  - { route: N1, use: solve, target: A, height_m: 2655, speed_mps: 40, count: 40,
      line: { from: [44.9787, 124.52], to: [44.9787, 124.64], direction: both } }
  - { route: S1, use: solve, target: A, height_m: 4655, speed_mps: 80, count: 40,
      line: { from: [44.9247, 124.52], to: [44.9247, 124.64], direction: both } }
  # East and west of B, both ways, the other speed at each height.
  - { route: E1, use: solve, target: B, height_m: 2660, speed_mps: 80, count: 40,
      line: { from: [44.90, 124.6177], to: [45.02, 124.6177], direction: both } }
  - { route: W1, use: solve, target: B, height_m: 4660, speed_mps: 40, count: 40,
      line: { from: [44.90, 124.5417], to: [45.02, 124.5417], direction: both } }
  # Orbits of C, each way: the gimbal azimuth swept, the body banked.
  - { route: O1, use: solve, target: C, height_m: 3150, count: 60,
      orbit: { centre: [44.9562639, 124.5924389], radius_m: 3500, direction: clockwise } }
  - { route: O2, use: solve, target: C, height_m: 3650, count: 60,
      orbit: { centre: [44.9562639, 124.5924389], radius_m: 4500, direction: counterclockwise } }
  # Held out: lines of another day's survey flight, all three points.
  - { route: V1, use: validate, target: A, height_m: 3155, speed_mps: 55, count: 50,
      line: { from: [44.9427, 124.50], to: [44.9427, 124.66], direction: forward } }
  - { route: V2, use: validate, target: B, height_m: 3160, speed_mps: 65, count: 50,
      line: { from: [44.9697, 124.66], to: [44.9697, 124.50], direction: forward } }
  - { route: V2, use: validate, target: C, height_m: 3150, speed_mps: 65, count: 50,
      line: { from: [44.93, 124.605], to: [44.99, 124.605], direction: forward } }
