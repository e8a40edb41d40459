format: eocal-prior/1
mean: { range_bias_m: 1.5, lever_arm_x_m: 0.45, time_offset_s: 0.04 }
std: { range_bias_m: 0.3, lever_arm_x_m: 0.02, time_offset_s: 0.01 }
correlation: [[1, 0, 0.2], [0, 1, 0], [0.2, 0, 1]]
