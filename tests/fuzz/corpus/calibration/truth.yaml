format: eocal-calibration/1
method: nonlinear
parameters_deg:
  pos_yaw: 0.206
  pos_pitch: -0.198
  pos_roll: -0.098
  gimbal_azimuth: 0.061
  gimbal_pitch: 0.097
warnings:
  - "not estimated: these are the errors examples/flight was simulated with"
outliers: []
