# The EKF on a real AR.Drone 2.0 through the ardrone_autonomy driver, and on the simulator's
# ardrone2 profile, which imitates it. The filter's noise figures are its own defaults
# (include/imav_ekf/params.h, with their sources); this file states the sensor interface: the
# driver stamps every message with the time it arrived (ros::Time::now() on reception), so each
# stamp is late by the stream's delay, which the filter takes off. The delays are those tum_ardrone
# measured and built into its estimator (Engel, Sturm, Cremers, "Camera-Based Navigation of a
# Low-Cost Quadrocopter", IROS 2012, and its code's constants): navdata reaches the ground about
# 25 ms after it is measured (a ping of about 25 ms); its velocity describes a moment about 40 ms
# before its attitude; the video comes about 75 ms after the attitude (40-500 ms seen).
imu_delay: 0.025        # s: the attitude and IMU of navdata, on arrival
velocity_delay: 0.065   # s: 25 ms of link plus 40 ms of the on-board velocity's own lag
altitude_delay: 0.025   # s: the ultrasound, in the same navdata packet as the attitude
pose_delay: 0.100       # s: 25 ms plus the video's 75 ms after the attitude
pose_time_sigma: 0.050  # s: the video's delay varies (tum_ardrone: 75 ms usual, 40-500 ms seen), and
                        # the driver stamps on arrival: the pose's moment is known to about this
                        # once pose_delay is taken off (the usual spread; the long tail is gated)
# A real camera's calibration is never exact: a careful checkerboard calibration of a 640x360
# camera leaves its principal point a few pixels off (about 0.5 deg) and its focal length about
# 1 % off, and the camera's mount in the hull is known to about 0.5 deg. Those errors are the
# same from frame to frame, changing only as the view does, so they do not average out over the
# frames as the corners' own noise (which the PnP covariance carries) does: they are the poses'
# correlated error (params.h), about 1 deg of attitude (uniform within 1 deg: 0.6 deg one sigma,
# 0.01 rad). An angle moves the position in proportion to the distance to the landmarks: 0.01 m
# per metre across the line of sight, and with the focal length's 1 % (0.6 % one sigma) along it,
# about 0.012 m per metre, 4 cm at 3 m and 10 cm at 8 m (PnP gives each pose's range), never less
# than 2 cm. The view, and with it the error, changes over about a second of flight (at 0.5 m/s,
# 3-8 m from the house, it turns by a few degrees a second).
pose_position_sigma_correlated: 0.02        # m
pose_position_sigma_correlated_per_m: 0.012 # m per m of range
pose_orientation_sigma_correlated: 0.01     # rad
pose_correlation_time: 1.0                  # s
# The corners' white noise as the PnP covariance carries it, raised for what it leaves out (the
# codec's blocks, the rolling shutter's skew at speed): floors above the filter's defaults.
pose_position_sigma_floor: 0.03    # m (default 0.02)
pose_orientation_sigma_floor: 0.005 # rad (default 0.005)
