// One door or window frame found in one image: what the library returns and every output
// (message, JSON, debug image) is made from.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>

namespace imav::detector {

constexpr const char* kDoorId = "door";      // the red frame (imav_msgs/Landmark DOOR)
constexpr const char* kWindowId = "window";  // the blue frame (imav_msgs/Landmark WINDOW)
constexpr const char* kRedName = "red";
constexpr const char* kBlueName = "blue";

struct FrameDetection {
  // Which frame: "door" or "window". With one frame of each colour in the arena the colour says
  // which; an arena with several frames of one colour would leave it empty (unidentified) and let
  // the filter's prior decide through gated data association (not done yet).
  std::string id;
  std::string colour;  // "red" or "blue": what the image says, whatever the identity
  double score = 0.0;  // 0..1: edge support and line fit
  bool partial = false;  // cut by the image border or partly hidden: some corners may be invalid
  // The frame's four OUTER corners, ordered top-left, top-right, bottom-right, bottom-left as the
  // camera sees them. Raw: pixels of the image as received; undistorted: the same points with the
  // lens distortion removed, in pixels of the same K. Only corners with corner_valid are measured.
  std::array<Eigen::Vector2d, 4> corners_raw;
  std::array<Eigen::Vector2d, 4> corners_undistorted;
  std::array<double, 4> sigma_px{};     // one-sigma uncertainty of each raw corner, per axis
  std::array<bool, 4> corner_valid{};
};

}  // namespace imav::detector
