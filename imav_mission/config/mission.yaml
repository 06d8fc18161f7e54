# The default IMAV 2016 indoor mission: take off, find the façade, line up on the chosen entry,
# cross it, fly to the landing zone on the EKF's dead-reckoning, land. Points are names of the
# shared arena (src/imav_common/config/arena.yaml), never coordinates.
# Read by imav::mission::LoadMissionSpec; an unknown key is refused, a missing one takes the default
# shown here.

preferred_entry: window        # window or door; the launch's entry:= argument overrides it

safety:
  mission_timeout_s: 120.0     # sim seconds; then land wherever the drone is
  landmark_lost_s: 1.0         # no door or window detected for this long = lost
  search_timeout_s: 15.0       # hold and search this long, then land outside
  camera_timeout_s: 1.5        # 45 frames at 30 Hz without an image: the stream stopped. The
                               # AR.Drone's video freezes for 0.1-0.5 s now and then, and after a
                               # lost packet its decoder may give no picture until the next IDR
                               # frame, up to 1 s later: ride those out
  hover_before_land_s: 2.0     # emergency: hover this long, then land
  recover_s: 1.0               # before the entry, an EKF running again this long (re-initialised
  max_recoveries: 2            # from a fresh PnP pose) lets the mission resume, this many times
  sigma_factor: 3.0            # cross only when 3 sigma of position fits in the entry's clearance
  drone_half_width: 0.26       # AR.Drone 2.0 indoor hull, 0.52 m across
  drone_half_height: 0.08
  settle_s: 0.5                # aligned and healthy for this long before committing
  align_speed_tolerance: 0.15  # m/s
  align_yaw_tolerance_deg: 5.0
  search_yaw_rate: 0.15        # fraction of the yaw-rate limit (15 deg/s) while sweeping
  search_backoff: 1.0          # m: searching, back away from the façade to see more of it

# Cascaded position controller (see include/imav_mission/controller.h).
controller:
  kp_pos_xy: 0.9
  kp_vel_xy: 1.8
  ki_vel_xy: 0.3
  integral_limit: 0.5
  drag_ff: 1.0
  max_speed_xy: 0.8
  max_accel_xy: 0.6            # gentle starts: the EKF and the camera prefer them
  kp_z: 1.2
  max_speed_z: 0.5
  kp_yaw: 1.5
  max_yaw_rate: 0.8

behaviours:
  - take_off: {timeout_s: 10.0}
  - find_facade: {timeout_s: 30.0, yaw_deg: 0.0}
  # 3 m in front of the window keeps its whole frame in the camera's +-18 deg vertical view; the
  # door's frame is 2.1 m tall from the floor, so it needs 4 m with the camera at its centre height.
  - align_with_entry: {distance: 3.0, door_distance: 4.0, speed: 0.8, tolerance: 0.15, timeout_s: 45.0}
  # No landmark is in view from about 2 m before the façade to the landing: the EKF dead-reckons on
  # the on-board velocity, whose bias drifts (about 0.05 m/s at 2 sigma after 20 s), so the crossing
  # and the leg inside are flown briskly: drift grows with the time spent blind, not the distance.
  - cross_entry: {speed: 0.7, beyond: 1.0, timeout_s: 30.0}
  - go_to_point_inside: {point: landing_zone_centre, altitude: 1.0, speed: 0.7, tolerance: 0.15, timeout_s: 30.0}
  - land: {}
