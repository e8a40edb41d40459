format: eocal-calibration/1
method: linear
parameters_deg: {pos_yaw: 0.2, pos_pitch: 0, pos_roll: 0, gimbal_azimuth: 0, gimbal_pitch: 0}
std_deg: {pos_yaw: 0.2, pos_pitch: 0, pos_roll: 0, gimbal_azimuth: 0, gimbal_pitch: 0}
correlation: [[1,0,0,0,0],[0,1,0,0,0],[0,0,1,0,0],[0,0,0,1,0],[0,0,0,0,1]]
outliers: [{line: 5, target_id: P1, residual_m: 4}]
lever_arm_m: [1, 2, 3]
