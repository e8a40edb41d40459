# The paper's Table 1 random errors (1 sigma), eocal's default input noise.
# Keys are the measurement columns; values are in those columns' units.
format: eocal-noise/1
noise:
  lat_deg: 0.0001            # about 11 m
  lon_deg: 0.00012           # about 9.5 m here (Table 1 labels it "Altitude")
  height_m: 10
  roll_deg: 0.02
  pitch_deg: 0.02
  yaw_deg: 0.05
  gimbal_azimuth_deg: 0.027
  gimbal_pitch_deg: 0.027
  range_m: 5
