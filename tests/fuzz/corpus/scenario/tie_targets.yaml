# A calibration flight of tie targets: one surveyed control point (A) and a
# dozen unsurveyed ground features (T01-T12: road crossings, building corners)
# that the tracker holds while the aircraft circles each of them, with
# today's instruments (examples/noise_modern.yaml). Surveying is the costly
# part of a calibration flight; here one point is surveyed and the angles
# come from the twelve tie targets' sightings from every heading
# (calib/README.md, "tie targets"). T13 is seen only from one short line, in
# one direction: its lines of sight lie within a few degrees, so it cannot
# help and is left out with a warning. Line V1 over A, flown later, is held
# out for validation.
#
#   eocal simulate examples/tie_targets.yaml -o /tmp/ties
#   eocal calibrate --measurements /tmp/ties/measurements.csv \
#       --control-points /tmp/ties/control_points.csv --noise examples/noise_modern.yaml \
#       --tie-targets --holdout-routes V1 --targets-out /tmp/ties/targets.csv -o /tmp/ties/calibration.yaml
format: eocal-scenario/1
name: tie_targets
seed: 2027
speed_mps: 60
turn_s: 90

truth_deg: { pos_yaw: 0.206, pos_pitch: -0.198, pos_roll: -0.098, gimbal_azimuth: 0.061, gimbal_pitch: 0.097 }

noise: { lat_deg: 2.7e-7, lon_deg: 3.8e-7, height_m: 0.05, roll_deg: 0.005, pitch_deg: 0.005,
         yaw_deg: 0.008, gimbal_azimuth_deg: 0.003, gimbal_pitch_deg: 0.003, range_m: 0.5 }

gimbal_limits: { pitch_min_deg: 0, pitch_max_deg: 110 }

attitude:
  crab_deg:  { mean: 0.0, sigma: 1.0, correlation_s: 60 }
  roll_deg:  { mean: 0.0, sigma: 1.0, correlation_s: 20 }
  pitch_deg: { mean: 1.5, sigma: 0.5, correlation_s: 30 }

control_points:
  - { id: A, lat_deg: 44.9517639, lon_deg: 124.5797389, height_m: 155, sigma_m: 0.02 }

# Four by three, about a kilometre apart, at heights from 140 to 175 m.
tie_targets:
  - { id: T01, lat_deg: 44.9607639, lon_deg: 124.5670389, height_m: 147 }
  - { id: T02, lat_deg: 44.9607639, lon_deg: 124.5797389, height_m: 154 }
  - { id: T03, lat_deg: 44.9607639, lon_deg: 124.5924389, height_m: 161 }
  - { id: T04, lat_deg: 44.9607639, lon_deg: 124.6051389, height_m: 168 }
  - { id: T05, lat_deg: 44.9697639, lon_deg: 124.5670389, height_m: 175 }
  - { id: T06, lat_deg: 44.9697639, lon_deg: 124.5797389, height_m: 146 }
  - { id: T07, lat_deg: 44.9697639, lon_deg: 124.5924389, height_m: 153 }
  - { id: T08, lat_deg: 44.9697639, lon_deg: 124.6051389, height_m: 160 }
  - { id: T09, lat_deg: 44.9787639, lon_deg: 124.5670389, height_m: 167 }
  - { id: T10, lat_deg: 44.9787639, lon_deg: 124.5797389, height_m: 174 }
  - { id: T11, lat_deg: 44.9787639, lon_deg: 124.5924389, height_m: 145 }
  - { id: T12, lat_deg: 44.9787639, lon_deg: 124.6051389, height_m: 152 }
  - { id: T13, lat_deg: 44.9427639, lon_deg: 124.6178389, height_m: 150 }

segments:
  # A line each side of A, both ways.
  - { route: L1, use: solve, target: A, height_m: 3155, count: 20,
      line: { from: [44.9787, 124.52], to: [44.9787, 124.64], direction: both } }
  - { route: L2, use: solve, target: A, height_m: 3155, count: 20,
      line: { from: [44.9247, 124.52], to: [44.9247, 124.64], direction: both } }
  # An orbit of each tie target, alternately clockwise and counterclockwise,
  # at 3 and 4 km radius: every heading, the gimbal's azimuth swept.
  - { route: O01, use: solve, target: T01, height_m: 3147, count: 24,
      orbit: { centre: [44.9607639, 124.5670389], radius_m: 3000, direction: clockwise } }
  - { route: O02, use: solve, target: T02, height_m: 3404, count: 24,
      orbit: { centre: [44.9607639, 124.5797389], radius_m: 4000, direction: counterclockwise } }
  - { route: O03, use: solve, target: T03, height_m: 3661, count: 24,
      orbit: { centre: [44.9607639, 124.5924389], radius_m: 3000, direction: clockwise } }
  - { route: O04, use: solve, target: T04, height_m: 3168, count: 24,
      orbit: { centre: [44.9607639, 124.6051389], radius_m: 4000, direction: counterclockwise } }
  - { route: O05, use: solve, target: T05, height_m: 3425, count: 24,
      orbit: { centre: [44.9697639, 124.5670389], radius_m: 3000, direction: clockwise } }
  - { route: O06, use: solve, target: T06, height_m: 3646, count: 24,
      orbit: { centre: [44.9697639, 124.5797389], radius_m: 4000, direction: counterclockwise } }
  - { route: O07, use: solve, target: T07, height_m: 3153, count: 24,
      orbit: { centre: [44.9697639, 124.5924389], radius_m: 3000, direction: clockwise } }
  - { route: O08, use: solve, target: T08, height_m: 3410, count: 24,
      orbit: { centre: [44.9697639, 124.6051389], radius_m: 4000, direction: counterclockwise } }
  - { route: O09, use: solve, target: T09, height_m: 3667, count: 24,
      orbit: { centre: [44.9787639, 124.5670389], radius_m: 3000, direction: clockwise } }
  - { route: O10, use: solve, target: T10, height_m: 3174, count: 24,
      orbit: { centre: [44.9787639, 124.5797389], radius_m: 4000, direction: counterclockwise } }
  - { route: O11, use: solve, target: T11, height_m: 3395, count: 24,
      orbit: { centre: [44.9787639, 124.5924389], radius_m: 3000, direction: clockwise } }
  - { route: O12, use: solve, target: T12, height_m: 3652, count: 24,
      orbit: { centre: [44.9787639, 124.6051389], radius_m: 4000, direction: counterclockwise } }
  # T13: three sightings from one short line, one way.
  - { route: P1, use: solve, target: T13, height_m: 3150, count: 3,
      line: { from: [44.9157, 124.6160], to: [44.9157, 124.6196], direction: forward } }
  # Held out: a later line over A.
  - { route: V1, use: validate, target: A, height_m: 3155, speed_mps: 55, count: 40,
      line: { from: [44.9427, 124.50], to: [44.9427, 124.66], direction: forward } }
