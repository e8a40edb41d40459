format: eocal-prior/1
mean: { pos_yaw: 0.2 }
std: { pos_yaw: 0.05 }
