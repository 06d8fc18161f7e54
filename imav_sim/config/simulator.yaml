# imav_sim/Simulator: every private parameter with its default (load with <rosparam file=... />
# inside the nodelet's <node>, or set single <param>s). Units SI unless the name says otherwise.

# Shared models (launch files pass $(find imav_common)/config/...; defaults: imav_common/config_paths.h).
# arena_file: .../arena.yaml
# camera_info_file: .../ardrone_front.yaml
# camera_mount_file: .../front_camera_mount.yaml

seed: 1                    # every noise stream and the image noise derive from it
start_x: 0.0               # base_link start position in world, m; z below 0.065 = on the floor
start_y: 0.0
start_z: 0.0
start_yaw_deg: 0.0

# Time. Lockstep: one camera period, then sim/tick, then wait for sim/ack with the tick's stamp.
lockstep: true
lockstep_timeout_s: 2.0    # wall seconds without an ack before warning and going on
command_latency_frames: 0  # lockstep: 0 = the answer to a tick acts from that tick's instant on;
                           # 1 = from the next camera instant (one period of actuation latency),
                           # and the simulator steps the next period while the stack answers
tick_subscribers: 1        # lockstep: listeners on sim/tick to wait for before the first period
startup_timeout_s: 20.0    # wall seconds to wait for them before starting anyway
real_time_factor: 1.0      # free running only: 1 = real time, 0 = as fast as possible
camera_cut_time: -1.0      # s of sim time after which no images are published; < 0 = never

# Rates, Hz.
physics_rate: 1000.0
camera_rate: 30.0
imu_rate: 200.0
navdata_rate: 50.0
sonar_rate: 25.0
ground_truth_rate: 100.0

# IMU (ADIS16448 as RotorS models it).
imu_gyro_noise_density: 3.39e-4        # rad/s/sqrt(Hz)
imu_gyro_bias_random_walk: 3.88e-5     # rad/s^2/sqrt(Hz)
imu_gyro_turn_on_bias_sigma: 0.0087    # rad/s
imu_accel_noise_density: 4.0e-3        # m/s^2/sqrt(Hz)
imu_accel_bias_random_walk: 6.0e-3     # m/s^3/sqrt(Hz)
imu_accel_turn_on_bias_sigma: 0.196    # m/s^2

# Ultrasound altimeter (sensor_msgs/Range; -inf / +inf outside the valid range, REP-117).
sonar_noise_sigma: 0.01
sonar_min_range: 0.2
sonar_max_range: 3.0

# Navdata: the firmware's own estimates.
navdata_velocity_noise_sigma: 0.03       # m/s per sample
navdata_velocity_bias_random_walk: 0.005 # m/s/sqrt(s); the auto-hover drifts with it
navdata_attitude_noise_sigma_deg: 0.1
navdata_yaw_drift_random_walk_deg: 0.2   # deg/sqrt(s)
navdata_altitude_noise_sigma: 0.01       # m

# On-board controller (Parrot SDK indoor defaults; Aerostack's identified models).
max_tilt_deg: 12.0
max_vertical_speed: 0.7    # m/s
max_yaw_rate_deg: 100.0    # deg/s
altitude_min: 0.5          # m, in flight
altitude_max: 3.0
takeoff_altitude: 1.0
pitch_tau: 0.04            # s
roll_tau: 0.065
yaw_rate_wn: 8.5           # rad/s
yaw_rate_zeta: 0.75
vz_wn: 3.8
vz_zeta: 0.44
crash_speed: 1.0           # m/s into house or frame: CRASHED
crash_speed_ground: 2.0    # m/s into the ground: CRASHED
mass: 0.42                 # kg

# Camera image (renderer.h RenderSettings).
render: true               # false: no images (ticks and ground-truth corners still run)
ambient: 0.55
sun: 0.45
sun_direction: [-0.4, 0.3, -0.85]
exposure: 1.0
image_noise_sigma: 2.0     # grey levels
motion_blur_samples: 1     # > 1 with exposure_time > 0: motion blur
exposure_time: 0.0         # s; the image stamp is the exposure's mid-time
distractors: false         # red and blue objects that are not frames
