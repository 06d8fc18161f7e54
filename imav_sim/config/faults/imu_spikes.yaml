# Transient: IMU spikes, 2 per second through the whole flight, each on one axis of one sample.
fault_imu_spike_rate: 2.0    # spikes per second
fault_imu_spike_gyro: 4.0    # rad/s
fault_imu_spike_accel: 30.0  # m/s^2
