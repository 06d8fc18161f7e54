// Subpixel corners: the frame's four outer edges are located at full resolution along their normals
// (the opponent channel's half-way crossing), mapped to undistorted pixels with the camera model
// (where the façade's straight edges are straight), fitted with lines and intersected.
#pragma once

#include <Eigen/Core>
#include <array>
#include <opencv2/core.hpp>
#include <vector>

#include "imav_common/camera_model.h"
#include "imav_detector/detector_options.h"
#include "imav_detector/opponent_colour.h"
#include "imav_detector/quad.h"

namespace imav::detector {

struct RefinedCorners {
  std::array<Eigen::Vector2d, 4> raw, undistorted;  // TL TR BR BL
  std::array<double, 4> sigma_px{};
  double support = 0.0;      // mean fraction of samples per side that found the edge
  double residual_px = 0.0;  // RMS distance of the edge points to their lines (undistorted)
};

struct RefineWorkspace {
  std::vector<Eigen::Vector2d> points;  // edge points of one side, undistorted
  std::vector<char> inlier;
  std::vector<cv::Point2f> outline, hull, poly;
};

// The quadrilateral of a coarse colour outline (pixels binned by `scale`) in undistorted
// full-resolution pixels, TL TR BR BL: there the frame is a true quadrilateral, so its corners
// are found even where the lens bends its sides. False when no 4-gon fits.
bool UndistortedQuad(const std::vector<cv::Point>& coarse_outline, int scale, const CameraModel& camera,
                     double epsilon_ratio, RefineWorkspace* ws, Quad* ideal);

// Refines `coarse` (undistorted full-resolution pixels, TL TR BR BL) on `rgb` (rgb8, full
// resolution); an edge is a step of at least `min_contrast` in the colour's opponent channel.
// False when a side has too little edge support, the lines do not meet inside the image, or the
// refined corners moved farther than `max_shift_px` (undistorted): then there is no detection, never a made-up corner.
bool RefineCorners(const cv::Mat& rgb, Colour colour, const CameraModel& camera, const Quad& coarse_ideal,
                   double max_shift_px, double min_contrast, const DetectorOptions& options, RefineWorkspace* ws, RefinedCorners* out);

}  // namespace imav::detector
