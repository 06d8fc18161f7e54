# imav_sim/Simulator: every private parameter with its default (load with <rosparam file=... />
# inside the nodelet's <node>, or set single <param>s). Units SI unless the name says otherwise.

# Shared models (launch files pass $(find imav_common)/config/...; defaults: imav_common/config_paths.h).
# arena_file: .../arena.yaml
# camera_info_file: .../ardrone_front.yaml
# camera_mount_file: .../front_camera_mount.yaml

# The sensor profile comes first: it sets the defaults of the keys below (src/sensor_profile.cc,
# with the source of every figure). ideal = the values written here; ardrone2 = the real drone
# through its driver, its value given in a comment as "ardrone2 X". A key set explicitly overrides
# the profile's value for it.
sensor_profile: ideal      # ideal or ardrone2
seed: 1                    # every noise stream, the image noise, the link and the drawn lens derive from it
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
imu_rate: 200.0            # ardrone2 50 (the driver republishes navdata at its 50 Hz loop rate)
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
# (ardrone2: an MPU-6050: 8.7e-5, 2.0e-5, 0.005, 3.9e-3, 2.0e-3, 0.1 for the six above)
imu_internal_rate: 0.0     # Hz: the sensor's own sample rate, whose noise a sample carries (0: imu_rate;
                           # ardrone2 200)
imu_unit_spread: 0.0       # each unit's noise and bias figures drawn in [1 - s, 1 + s] times the
                           # above (ardrone2 0.3)
imu_vibration_gyro: 0.0    # rad/s: rotor vibration amplitude (ardrone2 0.02)
imu_vibration_accel: 0.0   # m/s^2 (ardrone2 0.8)
imu_vibration_frequency: 110.0  # Hz (each unit's drawn within +-10 % of it)

# Ultrasound altimeter (sensor_msgs/Range; -inf / +inf outside the valid range, REP-117).
sonar_noise_sigma: 0.01
sonar_min_range: 0.2
sonar_max_range: 3.0
sonar_solids: false        # true: echoes from the house's solids under the drone too, not only the
                           # floor (ardrone2 true)
sonar_edge_dropout: 0.0    # probability of no echo over an edge, in [0, 1] (ardrone2 0.5)

# Navdata: the firmware's own estimates.
navdata_velocity_noise_sigma: 0.03       # m/s per sample
navdata_velocity_bias_random_walk: 0.005 # m/s/sqrt(s); the auto-hover drifts with it
navdata_attitude_noise_sigma_deg: 0.1
navdata_yaw_drift_random_walk_deg: 0.2   # deg/sqrt(s)
navdata_altitude_noise_sigma: 0.01       # m
navdata_velocity_noise_height: 0.0       # m: the velocity's noise and drift grow as
                                         # (1 + height / this); 0 = not with height (ardrone2 2.0)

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
command_latency: 0.0       # s a command takes to act, on top of command_latency_frames' period, in
                           # [0, 1) (ardrone2 0.067)

# The WiFi link and the ground driver (include/imav_sim/sensor_link.h LinkParams). Latencies are a
# base plus a uniform jitter in [0, jitter], seconds, in order within each stream.
stamp_on_arrival: false    # true: each message stamped when it reaches the driver, as ardrone_autonomy
                           # does (ros::Time::now()); false: at the moment it describes (ardrone2 true)
navdata_latency: 0.0       # s: navdata, and the IMU and altitude taken from it (ardrone2 0.020)
navdata_latency_jitter: 0.0  # s (ardrone2 0.010)
video_latency: 0.0         # s from the exposure to the image's arrival (ardrone2 0.080)
video_latency_jitter: 0.0  # s (ardrone2 0.050)
frame_drop_rate: 0.0       # probability that a frame is lost on the link, in [0, 1) (ardrone2 0.02)
freeze_rate: 0.0           # random video freezes per second (ardrone2 0.005)
freeze_min: 0.1            # s: a random freeze's length is uniform in [freeze_min, freeze_max]
freeze_max: 2.0            # s (ardrone2 0.5)
h264: false                # true: every frame encoded and decoded by H.264 (imav_codec, libx264
                           # baseline); a lost frame is a lost packet (ardrone2 true)
h264_bitrate_kbps: 4000    # kbit/s, the driver's default for 640x360
h264_keyframe_interval: 30 # frames between IDR frames

# Injected faults, in either profile (sensor_link.h FaultParams); off by default. Times are sim
# seconds of the moment the data describe; an _at < 0 means never.
fault_imu_spike_rate: 0.0        # IMU spikes per second on average (each sample spiked with a chance
                                 # of rate x its interval), each on one axis of one sample
fault_imu_spike_gyro: 4.0        # rad/s added by a spike
fault_imu_spike_accel: 30.0      # m/s^2 added by a spike
fault_imu_stamp_glitch_at: -1.0  # s: the first IMU message from then on is stamped...
fault_imu_stamp_glitch: 0.5      # ... this many seconds late (ahead of its neighbours)
fault_camera_freeze_at: -1.0     # s: no frame from then on...
fault_camera_freeze_s: 0.0       # ... for this many seconds
fault_corrupt_images_at: -1.0    # s: from then on...
fault_corrupt_images: 0          # ... this many images come malformed (wrong size, wrong
                                 # encoding, truncated data, in turn)
fault_navdata_dropout_at: -1.0   # s: no navdata (nor IMU, nor altitude) from then on...
fault_navdata_dropout_s: 0.0     # ... for this many seconds

# Camera image (renderer.h RenderSettings).
render: true               # false: no images (ticks and ground-truth corners still run)
ambient: 0.55
sun: 0.45
sun_direction: [-0.4, 0.3, -0.85]
exposure: 1.0
image_noise_sigma: 2.0     # grey levels
motion_blur_samples: 1     # > 1 with exposure_time > 0: motion blur from sub-frames (one Draw each: slow)
exposure_time: 0.0         # s the shutter is open (each row's, with a rolling shutter; ardrone2
                           # 0.010), shorter than the camera period; the image stamp is the
                           # exposure's mid-time. Blurs with motion_blur_samples > 1 or image_motion_blur
distractors: false         # red and blue objects that are not frames

# The camera as it really is (include/imav_sim/camera_effects.h, render/shutter_remap.h). Every
# effect is off under sensor_profile ideal (the images are then the same to the bit as without
# them); ardrone2 turns each on with the value in its comment. Each can be set on its own.
image_motion_blur: false   # true: each pixel averages its ray's light over exposure_time, from one
                           # Draw (image space, along the motion: shutter_remap.h; ardrone2 true)
image_motion_blur_max_taps: 8  # samples per pixel along the motion at most: 1, 2, 4 or 8 (ardrone2 4; fewer
                           # when the blur is shorter: one per pixel of its length)
rolling_shutter_readout: 0.0   # s from the first row's exposure mid-time to the last's, shorter
                           # than the camera period (ardrone2 0.027); the image stamp is then the
                           # middle row's exposure mid-time and row v's is
                           # stamp + (v / (height - 1) - 0.5) * readout (imav_common
                           # RollingShutterRowOffset); the corner truth follows each row's time
vignetting: 0.0            # share of the light lost at the image's farthest corner, in [0, 1),
                           # quadratic in the distance from the principal point (ardrone2 0.30)
auto_exposure: false       # true: a gain on the light that follows the scene's mean luma
                           # (ardrone2 true)
auto_exposure_target: 125.0        # grey levels of mean luma, in (0, 255) (the take-off view's at
                                   # gain 1, without vignetting)
auto_exposure_time_constant: 0.3   # s: first-order lag of the log gain (ardrone2 0.3)
auto_exposure_min_gain: 0.5        # in (0, 1]
auto_exposure_max_gain: 2.0        # in [1, 4)
lens: nominal              # the lens the images and the ground-truth corners are really made
                           # through; camera_info and the mount published stay the nominal ones
                           # (camera_info_file, camera_mount_file):
                           #   nominal = those;
                           #   drawn = those off by a calibration error drawn per flight from the
                           #     seed, within the bounds below (ardrone2);
                           #   driver_published = ardrone_autonomy's published front calibration
                           #     (fx 569.88, fy 568.01, cx 331.40, cy 135.88, k1 -0.5266,
                           #     k2 0.2744, p1 0.0211, p2 -0.0064), a stress case: its cy is 58 px
                           #     from ours, about 6 deg of pitch
lens_focal_error: 0.01     # drawn: fx and fy each times 1 + U(-e, e), e in [0, 0.2]
lens_centre_error: 5.0     # drawn: cx and cy each plus U(-e, e) pixels, e in [0, 50]
lens_k1_error: 0.02        # drawn: k1 plus U(-e, e), e in [0, 0.2]
lens_mount_error_deg: 0.5  # drawn: the camera link turned by U(-e, e) deg in roll, pitch and yaw
                           # each, e in [0, 10]
