# AR.Drone 2.0 front camera, streamed at 640x360: the calibration Aerostack uses
# (config/drone1/ardrone_front.yaml). The one place the intrinsics live; the simulator renders with
# them (distortion included) and publishes them as camera_info, and every consumer reads that.
image_width: 640
image_height: 360
camera_name: ardrone_front
camera_matrix:
  rows: 3
  cols: 3
  data: [564.45, 0.0, 324.24, 0.0, 562.40, 194.37, 0.0, 0.0, 1.0]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [-0.5144, 0.2767, 0.0047, 0.0002, 0.0]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
projection_matrix:
  rows: 3
  cols: 4
  data: [564.45, 0.0, 324.24, 0.0, 0.0, 562.40, 194.37, 0.0, 0.0, 0.0, 1.0, 0.0]
