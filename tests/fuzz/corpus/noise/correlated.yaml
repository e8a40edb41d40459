# The noise of examples/correlated_flight.yaml as its POS reports it: the
# sigmas of examples/noise_modern.yaml, the POS's errors first-order
# Gauss-Markov in time (docs/formats.md, the noise file, format 2).
format: eocal-noise/2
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
correlation_time_s:
  lat_deg: 300
  lon_deg: 300
  height_m: 300
  roll_deg: 100
  pitch_deg: 100
  yaw_deg: 100
