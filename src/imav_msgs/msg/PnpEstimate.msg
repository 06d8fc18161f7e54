# One PnP method's answer for one image.
string method
bool ok
string status                           # "ok" or the reason it is not
uint32 num_points
float64 reproj_rms_px
float64 time_us
geometry_msgs/Pose world_in_camera      # x_cam = R X_world + t, as PnP solves it
geometry_msgs/PoseWithCovariance base_in_world   # the drone's pose; covariance in REP-103 order
float64 range_m                         # mean distance from the camera to the points used, m (0 unless ok)
