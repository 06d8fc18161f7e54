// The generator's camera: a pose in the world and the lens, its own code (never imav_common's
// CameraModel). Ground truth goes through OpenCV's cv::projectPoints; the rasteriser goes the other
// way, from a (sub)pixel to its ray, by inverting the same plumb_bob formula with Newton's method.
// A test checks that the two agree to a micro-pixel, so the pictures and their truth cannot drift apart.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <vector>

#include "imav_imagery/config.h"

namespace imav::imagery {

// The camera's optical frame in the world: x right, y down, z forward.
struct CameraPose {
  Eigen::Matrix3d R_world_cam = Eigen::Matrix3d::Identity();  // columns: the optical axes in world
  Eigen::Vector3d position = Eigen::Vector3d::Zero();          // optical centre in world
};

// A camera at `position` looking at `target` (world up is +z), then turned by `yaw_deg` (about its
// own y axis, positive to the right), `pitch_deg` (about its x axis, positive up) and rolled by
// `roll_deg` about its optical axis (positive clockwise in the image).
CameraPose LookAt(const Eigen::Vector3d& position, const Eigen::Vector3d& target, double yaw_deg, double pitch_deg,
                  double roll_deg);

class Lens {
 public:
  explicit Lens(const CameraSpec& spec);
  const CameraSpec& spec() const { return spec_; }

  // Normalised undistorted coordinates (x/z, y/z) to the distorted pixel: plumb_bob, OpenCV's formula.
  Eigen::Vector2d Distort(const Eigen::Vector2d& xy) const;
  // The inverse: the normalised coordinates whose distorted pixel is `uv`. False when Newton's
  // method does not converge to 1e-10 px (outside the lens's monotonic zone).
  bool Undistort(const Eigen::Vector2d& uv, Eigen::Vector2d* xy) const;

  // World points to distorted pixels with cv::projectPoints (the ground truth's projection); a
  // point behind the camera (z <= 1 mm) gets NaN.
  std::vector<Eigen::Vector2d> ProjectWithOpenCv(const CameraPose& pose, const std::vector<Eigen::Vector3d>& world) const;

  bool InImage(const Eigen::Vector2d& uv, double margin) const {
    return uv.x() >= margin - 0.5 && uv.y() >= margin - 0.5 && uv.x() <= spec_.width - 0.5 - margin &&
           uv.y() <= spec_.height - 0.5 - margin;
  }

 private:
  CameraSpec spec_;
};

}  // namespace imav::imagery
