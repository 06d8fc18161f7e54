#include "imav_detector/landmark_msg_conversion.h"

namespace imav::detector {

imav_msgs::Landmark ToLandmarkMsg(const FrameDetection& d) {
  imav_msgs::Landmark m;
  m.id = d.id;
  m.score = d.score;
  for (int k = 0; k < 4; ++k) {
    m.corner_valid[k] = d.corner_valid[k];
    m.corners_raw[2 * k] = d.corners_raw[k].x();
    m.corners_raw[2 * k + 1] = d.corners_raw[k].y();
    m.corners_undistorted[2 * k] = d.corners_undistorted[k].x();
    m.corners_undistorted[2 * k + 1] = d.corners_undistorted[k].y();
    m.sigma_px[k] = d.sigma_px[k];
  }
  return m;
}

}  // namespace imav::detector
