format: eocal-calibration/2
method: nonlinear
parameters_deg:
  pos_yaw: 0.206
  pos_pitch: -0.198
  pos_roll: -0.098
  gimbal_azimuth: 0.061
  gimbal_pitch: 0.097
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
estimated: []
warnings:
  - "not estimated: these are the errors examples/flight was simulated with"
outliers: []
