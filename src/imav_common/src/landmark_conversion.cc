#include "imav_common/ros/landmark_conversion.h"

namespace imav {

imav_msgs::Landmark ToLandmarkMsg(const std::string& id, double score,
                                  const std::array<Eigen::Vector2d, 4>& corners_raw,
                                  const std::array<Eigen::Vector2d, 4>& corners_undistorted,
                                  const std::array<double, 4>& sigma_px, const std::array<bool, 4>& corner_valid) {
  imav_msgs::Landmark m;
  m.id = id;
  m.score = score;
  for (int k = 0; k < 4; ++k) {
    m.corner_valid[k] = corner_valid[k];
    m.corners_raw[2 * k] = corners_raw[k].x();
    m.corners_raw[2 * k + 1] = corners_raw[k].y();
    m.corners_undistorted[2 * k] = corners_undistorted[k].x();
    m.corners_undistorted[2 * k + 1] = corners_undistorted[k].y();
    m.sigma_px[k] = sigma_px[k];
  }
  return m;
}

}  // namespace imav
