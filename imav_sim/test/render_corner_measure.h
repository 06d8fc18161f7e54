// Measures the outer corners of a landmark's frame in a rendered image from its intensities alone
// (no projection of the arena involved), to check the renderer's geometry against CameraModel.
//
// The frame is the largest connected region of pixels whose opponent colour (red: O1 = (R-G)/sqrt2,
// blue: O2 = (B-G)/sqrt2) exceeds half the brightest. Along every row (left and right outer edges)
// and column (top and bottom) away from the corners, the outer edge is where the profile crosses
// halfway between the bar's level and the background's; those points are undistorted, a straight
// line is fitted to each edge, adjacent lines are intersected and the intersections re-distorted.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>

#include "imav_common/camera_model.h"
#include "render_test_util.h"

namespace imav::sim::test {

struct MeasuredFrame {
  std::array<Eigen::Vector2d, 4> corners;  // distorted pixels, Corner order (arena.h)
  std::array<int, 4> edge_points{};        // edge points used: left, top, right, bottom
  std::array<double, 4> edge_rms{};        // RMS distance of the edge points from their line, pixels
};

// `red`: the door's colour, else the window's. False with a reason when the frame is not found
// cleanly (too few edge points).
bool MeasureFrame(const Image& image, const CameraModel& camera, bool red, MeasuredFrame* out, std::string* why);

}  // namespace imav::sim::test
