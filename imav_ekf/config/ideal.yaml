# The EKF on the simulator's ideal profile: that interface stamps every message at the instant it
# describes and delivers it at once, so nothing is late. The noise figures stay the filter's own
# (include/imav_ekf/params.h), which are not the simulator's.
imu_delay: 0.0
velocity_delay: 0.0
altitude_delay: 0.0
pose_delay: 0.0
