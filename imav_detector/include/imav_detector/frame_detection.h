// One door or window frame found in one image: what the library returns and every output
// (message, JSON, debug image) is made from.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>

namespace imav::detector {

constexpr const char* kDoorId = "door";      // the red frame (imav_msgs/Landmark DOOR)
constexpr const char* kWindowId = "window";  // the blue frame (imav_msgs/Landmark WINDOW)

struct FrameDetection {
  std::string id;
  double score = 0.0;  // 0..1: agreement of colour and shape, edge support and line fit
  // The frame's four OUTER corners, ordered top-left, top-right, bottom-right, bottom-left as the
  // camera sees them. Raw: pixels of the image as received; undistorted: the same points with the
  // lens distortion removed, in pixels of the same K.
  std::array<Eigen::Vector2d, 4> corners_raw;
  std::array<Eigen::Vector2d, 4> corners_undistorted;
  std::array<double, 4> sigma_px{};     // one-sigma uncertainty of each raw corner
  std::array<bool, 4> corner_valid{};   // all true: partial frames are not reported (README)
};

}  // namespace imav::detector
