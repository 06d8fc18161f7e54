# The EKF's health, published after every processed vision frame (and on every state change).
uint8 UNINITIALISED=0
uint8 RUNNING=1
uint8 LOST=2

std_msgs/Header header        # the filter's current time
uint8 state
string message
time last_frame_stamp         # stamp of the last vision frame the filter has processed
uint32 pose_accepted
uint32 pose_rejected
uint32 altitude_accepted
uint32 altitude_rejected
uint32 velocity_accepted
uint32 velocity_rejected
uint32 dropped_too_old
uint32 resets
uint32 imu_glitches          # IMU samples whose stamp left the sequence alone: dropped
uint32 imu_spikes            # IMU samples whose values jumped alone: their predecessor's used
float64 last_pose_nis
float64 last_altitude_nis
float64 last_velocity_nis
float64 position_sigma_max    # largest one-sigma position uncertainty, metres
float64 gyro_noise_scale      # the variance scales the filter gives the IMU's white noise, from
float64 accel_noise_scale     # the IMU's own samples (1: the assumed densities)
