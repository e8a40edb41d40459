format: eocal-calibration/2
method: nonlinear
parameters_deg: {pos_yaw: 0.2006, pos_pitch: -0.1976, pos_roll: -0.0981, gimbal_azimuth: 0.0665, gimbal_pitch: 0.0968}
std_deg: {pos_yaw: 0.0088, pos_pitch: 0.0003, pos_roll: 0.0004, gimbal_azimuth: 0.0086, gimbal_pitch: 0.0006}
terms: {gimbal_pitch_index: 0, gimbal_collimation: 0, gimbal_axis_tilt: 0, range_bias_m: 1.817, range_scale_ppm: 0,
        lever_arm_x_m: 0.417, lever_arm_y_m: 0, lever_arm_z_m: 0.273, time_offset_s: 0.046}
estimated: [pos_yaw, pos_pitch, pos_roll, gimbal_azimuth, gimbal_pitch, range_bias_m, time_offset_s]
std: {pos_yaw: 0.0088, pos_pitch: 0.0003, pos_roll: 0.0004, gimbal_azimuth: 0.0086, gimbal_pitch: 0.0006,
      range_bias_m: 0.031, time_offset_s: 0.0009}
correlation:
  - [1, 0.1, -0.16, -0.99, 0.08, -0.05, 0.11]
  - [0.1, 1, -0.02, -0.1, 0, 0.04, 0]
  - [-0.16, -0.02, 1, 0.16, -0.01, -0.03, -0.02]
  - [-0.99, -0.1, 0.16, 1, -0.08, 0.05, -0.11]
  - [0.08, 0, -0.01, -0.08, 1, 0.01, 0.02]
  - [-0.05, 0.04, -0.03, 0.05, 0.01, 1, 0.1]
  - [0.11, 0, -0.02, -0.11, 0.02, 0.1, 1]
outliers: [{line: 133, target_id: A, residual_m: 2.7}]
