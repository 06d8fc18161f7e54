# The camera calibration manoeuvre (docs/calibration.md): fly it with record:=true, then run
# imav_calibrate on the bag. It never enters the house: after the last view it lands outside.
# Far and near views at three heights and yaws of up to 20 deg, so that the door's and window's
# corners cross the whole image and the lens, not the pose, explains where they land; the legs
# between the views sweep yaw and height slowly (the attitude prior is read at each image's stamp).

preferred_entry: window

behaviours:
  - take_off: {timeout_s: 10.0}
  - find_facade: {timeout_s: 30.0, yaw_deg: 0.0}
  - go_to_point: {point: calib_far, altitude: 1.2, speed: 0.5, tolerance: 0.3, yaw_deg: 0.0, timeout_s: 30.0}
  - go_to_point: {point: calib_left, altitude: 1.8, speed: 0.5, tolerance: 0.3, yaw_deg: -15.0, timeout_s: 30.0}
  - go_to_point: {point: calib_near, altitude: 1.5, speed: 0.5, tolerance: 0.3, yaw_deg: 0.0, timeout_s: 30.0}
  - go_to_point: {point: calib_right, altitude: 0.8, speed: 0.5, tolerance: 0.3, yaw_deg: 20.0, timeout_s: 30.0}
  - go_to_point: {point: calib_near_right, altitude: 0.9, speed: 0.5, tolerance: 0.3, yaw_deg: 10.0, timeout_s: 30.0}
  - land: {}
