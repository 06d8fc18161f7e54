// A landmark's four corners as imav_msgs/Landmark: the one fill used by the detector (what it
// found) and the simulator (the ground truth). Corner k (top-left, top-right, bottom-right,
// bottom-left as the camera sees them) goes to [2k] (u) and [2k + 1] (v) of the corner arrays and
// to [k] of corner_valid and sigma_px.
#pragma once

#include <imav_msgs/Landmark.h>

#include <Eigen/Core>
#include <array>
#include <string>

namespace imav {

imav_msgs::Landmark ToLandmarkMsg(const std::string& id, double score,
                                  const std::array<Eigen::Vector2d, 4>& corners_raw,
                                  const std::array<Eigen::Vector2d, 4>& corners_undistorted,
                                  const std::array<double, 4>& sigma_px, const std::array<bool, 4>& corner_valid);

}  // namespace imav
