# The paper's flight experiment (section 3.2, tables 3-5), as eocal simulates it.
# Choices where the paper is silent are marked "chosen"; examples/README.md
# and examples/REPRODUCTION.md say why.
format: eocal-scenario/1
name: paper_flight
seed: 20201
speed_mps: 50          # chosen: a small UAV's cruise
turn_s: 120            # chosen: two minutes between lines

# The paper's flight estimate (section 3.2.2) taken as the truth.
truth_deg: { pos_yaw: 0.206, pos_pitch: -0.198, pos_roll: -0.098, gimbal_azimuth: 0.061, gimbal_pitch: 0.097 }

# The paper's Table 1 random errors (also eocal's default).
noise: { lat_deg: 0.0001, lon_deg: 0.00012, height_m: 10, roll_deg: 0.02, pitch_deg: 0.02,
         yaw_deg: 0.05, gimbal_azimuth_deg: 0.027, gimbal_pitch_deg: 0.027, range_m: 5 }

gimbal_limits: { pitch_min_deg: 0, pitch_max_deg: 110 }   # chosen: down to 20 deg above the horizon

# Chosen: straight and level lines flown by an autopilot, as the POS reports them.
attitude:
  crab_deg:  { mean: 0.0, sigma: 1.0, correlation_s: 60 }
  roll_deg:  { mean: 0.0, sigma: 1.0, correlation_s: 20 }
  pitch_deg: { mean: 1.0, sigma: 0.5, correlation_s: 30 }

# Table 3 (it lists longitude first); surveyed by DGPS to < 0.2 m.
control_points:
  - { id: P1, lat_deg: 44.9517639, lon_deg: 124.5797389, height_m: 155, sigma_m: 0.2 }
  - { id: P2, lat_deg: 44.9517556, lon_deg: 124.5818472, height_m: 155, sigma_m: 0.2 }
  - { id: P3, lat_deg: 44.9523944, lon_deg: 124.5809611, height_m: 155, sigma_m: 0.2 }
  - { id: P4, lat_deg: 44.9516056, lon_deg: 124.5810250, height_m: 155, sigma_m: 0.2 }

# Table 4's routes (heights are above the targets: + 155 m ellipsoidal) and
# Table 5's samples: S0 = P3 from L1-L3 (260) to solve; S1-S5 to validate.
# Directions are chosen so that the solve lines are flown both ways.
segments:
  # S0: 260 sightings of P3, split 87 / 87 / 86 (chosen).
  - { route: L1, use: solve, target: P3, height_m: 2655, count: 87,
      line: { from: [44.9594875, 124.5152661], to: [44.9594875, 124.6667839], direction: forward } }
  - { route: L2, use: solve, target: P3, height_m: 3155, count: 87,
      line: { from: [44.9406178, 124.5152661], to: [44.9406178, 124.6667839], direction: backward } }
  - { route: L3, use: solve, target: P3, height_m: 3655, count: 86,
      line: { from: [44.9594875, 124.5152661], to: [44.9594875, 124.6667839], direction: backward } }
  # S1, S2, S5 on L5; S3, S4 on L4.
  - { route: L5, use: validate, target: P1, height_m: 3155, count: 100,
      line: { from: [44.9594875, 124.5152661], to: [44.9594875, 124.6667839], direction: forward } }
  - { route: L5, use: validate, target: P2, height_m: 3155, count: 100,
      line: { from: [44.9594875, 124.5152661], to: [44.9594875, 124.6667839], direction: backward } }
  - { route: L4, use: validate, target: P3, height_m: 3155, count: 50,
      line: { from: [44.9406178, 124.5152661], to: [44.9406178, 124.6667839], direction: forward } }
  - { route: L4, use: validate, target: P4, height_m: 3155, count: 100,
      line: { from: [44.9406178, 124.5152661], to: [44.9406178, 124.6667839], direction: backward } }
  - { route: L5, use: validate, target: P1, height_m: 3155, count: 100,
      line: { from: [44.9594875, 124.5152661], to: [44.9594875, 124.6667839], direction: forward } }
