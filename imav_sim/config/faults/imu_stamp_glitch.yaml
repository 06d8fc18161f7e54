# Transient: the first IMU message after 10 s of flight (the approach) carries a stamp 0.5 s off.
fault_imu_stamp_glitch_at: 10.0  # sim seconds
fault_imu_stamp_glitch: 0.5      # seconds
