# A modern platform logged at 10 Hz, its POS's errors correlated in time as a
# real post-processed GNSS/IMU's are: the position wanders with a 300 s
# correlation time, the attitude (heading above all) with 100 s. Sightings a
# tenth of a second apart then share nearly all of their POS error, and a
# solve that takes them as independent claims a std 10 times too small.
# `eocal calibrate --noise examples/correlated_noise.yaml` gives the honest one
# (scripts/demo.sh shows both). Sigmas as examples/noise_modern.yaml.
format: eocal-scenario/1
name: correlated_flight
seed: 2412
speed_mps: 60
turn_s: 60

truth_deg: { pos_yaw: 0.206, pos_pitch: -0.198, pos_roll: -0.098, gimbal_azimuth: 0.061, gimbal_pitch: 0.097 }

noise: { lat_deg: 2.7e-7, lon_deg: 3.8e-7, height_m: 0.05, roll_deg: 0.005, pitch_deg: 0.005,
         yaw_deg: 0.008, gimbal_azimuth_deg: 0.003, gimbal_pitch_deg: 0.003, range_m: 0.5,
         correlation_time_s: { lat_deg: 300, lon_deg: 300, height_m: 300,
                               roll_deg: 100, pitch_deg: 100, yaw_deg: 100 } }

gimbal_limits: { pitch_min_deg: 0, pitch_max_deg: 110 }

attitude:
  crab_deg:  { mean: 0.0, sigma: 1.0, correlation_s: 60 }
  roll_deg:  { mean: 0.0, sigma: 1.0, correlation_s: 20 }
  pitch_deg: { mean: 1.5, sigma: 0.5, correlation_s: 30 }

control_points:
  - { id: A, lat_deg: 44.9517639, lon_deg: 124.5797389, height_m: 155 }
  - { id: B, lat_deg: 44.9607639, lon_deg: 124.5797389, height_m: 160 }

# Short passes north, south, east and west of the points, each both ways, at
# two heights: 8 passes of ~26 s, 10 sightings a second.
segments:
  - { route: N1, use: solve, target: A, height_m: 2655, every_s: 0.1,
      line: { from: [44.9787, 124.570], to: [44.9787, 124.590], direction: both } }
  - { route: S1, use: solve, target: A, height_m: 3655, every_s: 0.1,
      line: { from: [44.9247, 124.570], to: [44.9247, 124.590], direction: both } }
  - { route: E1, use: solve, target: B, height_m: 2660, every_s: 0.1,
      line: { from: [44.9537, 124.6177], to: [44.9677, 124.6177], direction: both } }
  - { route: W1, use: solve, target: B, height_m: 3660, every_s: 0.1,
      line: { from: [44.9537, 124.5417], to: [44.9677, 124.5417], direction: both } }
  # Held out: one pass of each point.
  - { route: V1, use: validate, target: A, height_m: 3155, every_s: 0.1,
      line: { from: [44.9427, 124.570], to: [44.9427, 124.590], direction: forward } }
  - { route: V2, use: validate, target: B, height_m: 3160, every_s: 0.1,
      line: { from: [44.9537, 124.6100], to: [44.9677, 124.6100], direction: forward } }
