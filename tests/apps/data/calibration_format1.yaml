# A calibration file as eocal wrote it before format 2 (INTERFACE.md section 2),
# with eocal's lever_arm_m. tests/apps/geolocate_e2e_test.cc checks that
# geolocate still gives, byte for byte, the targets format1_targets.csv holds,
# which the last format-1 eocal (commit bcf82df) wrote from it for
# examples/flight/measurements.csv.
format: eocal-calibration/1
method: nonlinear
parameters_deg:
  pos_yaw: 0.2137
  pos_pitch: -0.1912
  pos_roll: -0.1003
  gimbal_azimuth: 0.0588
  gimbal_pitch: 0.0994
std_deg: { pos_yaw: 0.4, pos_pitch: 0.014, pos_roll: 0.009, gimbal_azimuth: 0.4, gimbal_pitch: 0.009 }
correlation: [[1, 0, 0, -0.99, 0], [0, 1, 0, 0, 0], [0, 0, 1, 0, 0], [-0.99, 0, 0, 1, 0], [0, 0, 0, 0, 1]]
warnings: []
outliers: []
lever_arm_m: [0.35, -0.12, 0.48]
