format: eocal-calibration/2
method: nonlinear
noise_estimated:
  format: eocal-noise/2
  noise: {lat_deg: 2.7e-07, lon_deg: 3.8e-07, height_m: 0.05, roll_deg: 0.005, pitch_deg: 0.005, yaw_deg: 0.008, gimbal_azimuth_deg: 0.006, gimbal_pitch_deg: 0.006, range_m: 0.5}
  correlation_time_s: {lat_deg: 300, lon_deg: 300, height_m: 300, roll_deg: 100, pitch_deg: 100, yaw_deg: 100}
  estimate:
    rounds: 2
    converged: true
