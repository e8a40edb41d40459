# Today's instruments (1 sigma): a post-processed GNSS/IMU (3 cm horizontal,
# 5 cm vertical, 0.005 deg roll and pitch, 0.008 deg heading), a 17-bit
# gimbal encoder (360 / 2^17 = 0.0027 deg) and a 0.5 m laser rangefinder.
# Keys are the measurement columns; values are in those columns' units. At
# 45 deg of latitude 3 cm is 2.7e-7 deg of latitude and 3.8e-7 deg of
# longitude (one degree of longitude is 78.8 km there).
format: eocal-noise/1
noise:
  lat_deg: 2.7e-7
  lon_deg: 3.8e-7
  height_m: 0.05
  roll_deg: 0.005
  pitch_deg: 0.005
  yaw_deg: 0.008
  gimbal_azimuth_deg: 0.003
  gimbal_pitch_deg: 0.003
  range_m: 0.5
