# The instrument noise of klv_flight.yaml (before KLV's quantisation).
format: eocal-noise/1
noise: { lat_deg: 2.7e-7, lon_deg: 3.8e-7, height_m: 0.01, roll_deg: 0.001, pitch_deg: 0.001,
         yaw_deg: 0.0005, gimbal_azimuth_deg: 0.001, gimbal_pitch_deg: 0.001, range_m: 0.5 }
