# The paper's simulation (section 3.1.2): one control point, Table 1's
# installation errors and noise, 256 sightings "at different positions and
# in different attitudes". The paper does not say which: chosen here are two
# banked orbits (one each way) and four straight lines around the point, all
# 3000 m above it; examples/REPRODUCTION.md says why.
format: eocal-scenario/1
name: paper_simulation
seed: 3132
speed_mps: 60            # chosen
turn_s: 60

# Table 1's systematic errors.
truth_deg: { pos_yaw: 0.3, pos_pitch: -0.05, pos_roll: 0.2, gimbal_azimuth: -0.2, gimbal_pitch: 0.1 }

noise: { lat_deg: 0.0001, lon_deg: 0.00012, height_m: 10, roll_deg: 0.02, pitch_deg: 0.02,
         yaw_deg: 0.05, gimbal_azimuth_deg: 0.027, gimbal_pitch_deg: 0.027, range_m: 5 }

attitude:
  crab_deg:  { mean: 0.0, sigma: 1.0, correlation_s: 60 }
  roll_deg:  { mean: 0.0, sigma: 2.0, correlation_s: 20 }
  pitch_deg: { mean: 2.0, sigma: 1.0, correlation_s: 30 }

control_points:
  - { id: CP, lat_deg: 33.980849, lon_deg: 107.523239, height_m: 3132.10, sigma_m: 0 }

# 4 x 32 on lines + 2 x 64 on orbits = 256 to solve; the same geometry
# flown again (fresh noise) to validate, as the paper's Table 2 does on its
# own 256 sightings.
segments:
  - { route: N, use: solve, target: CP, height_m: 6132.1, count: 32,
      line: { from: [34.0078, 107.4590], to: [34.0078, 107.5875], direction: forward } }
  - { route: S, use: solve, target: CP, height_m: 6132.1, count: 32,
      line: { from: [33.9539, 107.4590], to: [33.9539, 107.5875], direction: backward } }
  - { route: E, use: solve, target: CP, height_m: 6132.1, count: 32,
      line: { from: [33.9270, 107.5556], to: [34.0349, 107.5556], direction: forward } }
  - { route: W, use: solve, target: CP, height_m: 6132.1, count: 32,
      line: { from: [33.9270, 107.4909], to: [34.0349, 107.4909], direction: backward } }
  - { route: OR, use: solve, target: CP, height_m: 6132.1, count: 64,
      orbit: { centre: [33.980849, 107.523239], radius_m: 3000, direction: clockwise } }
  - { route: OL, use: solve, target: CP, height_m: 6132.1, count: 64,
      orbit: { centre: [33.980849, 107.523239], radius_m: 4000, direction: counterclockwise } }
  - { route: VN, use: validate, target: CP, height_m: 6132.1, count: 32,
      line: { from: [34.0078, 107.4590], to: [34.0078, 107.5875], direction: forward } }
  - { route: VS, use: validate, target: CP, height_m: 6132.1, count: 32,
      line: { from: [33.9539, 107.4590], to: [33.9539, 107.5875], direction: backward } }
  - { route: VE, use: validate, target: CP, height_m: 6132.1, count: 32,
      line: { from: [33.9270, 107.5556], to: [34.0349, 107.5556], direction: forward } }
  - { route: VW, use: validate, target: CP, height_m: 6132.1, count: 32,
      line: { from: [33.9270, 107.4909], to: [34.0349, 107.4909], direction: backward } }
  - { route: VOR, use: validate, target: CP, height_m: 6132.1, count: 64,
      orbit: { centre: [33.980849, 107.523239], radius_m: 3000, direction: clockwise } }
  - { route: VOL, use: validate, target: CP, height_m: 6132.1, count: 64,
      orbit: { centre: [33.980849, 107.523239], radius_m: 4000, direction: counterclockwise } }
