// Ground-truth pixel positions of the door's and window's outer frame corners in one camera image:
// the arena's outer_corners projected through the shared camera model (distortion included) from
// the true optical pose. For evaluation only (detector and PnP errors from a bag).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

#include "imav_common/arena.h"
#include "imav_common/camera_model.h"

namespace imav::sim {

struct LandmarkTruth {
  std::string id;                                  // "door" or "window"
  std::array<Eigen::Vector2d, 4> raw;              // distorted pixels, Corner order
  std::array<Eigen::Vector2d, 4> undistorted;      // the same without distortion, same K
  std::array<bool, 4> valid{};                     // in front of the camera, inside the image, façade seen from outside
};

// Every landmark with at least one valid corner. `optical_in_world`: p_world = T * p_optical.
std::vector<LandmarkTruth> ProjectCorners(const Arena& arena, const CameraModel& camera,
                                          const Eigen::Isometry3d& optical_in_world);

}  // namespace imav::sim
