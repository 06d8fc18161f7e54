// Ground-truth pixel positions of the door's and window's outer frame corners in one camera image:
// the arena's outer_corners projected through the shared camera model (distortion included) from
// the true optical pose. For evaluation only (detector and PnP errors from a bag).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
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

// The same through a rolling shutter: each corner projected from the pose of the time its row is
// exposed (stamp + RollingShutterRowOffset of its row, imav_common/camera_model.h), found by
// fixed-point iteration (the row moves by less than a pixel per pixel of row: it converges
// geometrically), `pose_at(t)` giving the optical frame in world at t.
template <typename PoseAt>
std::vector<LandmarkTruth> ProjectCornersRollingShutter(const Arena& arena, const CameraModel& camera, double stamp,
                                                        double readout, const PoseAt& pose_at);

// One corner (`LandmarkTruth`'s fields for it) from one pose; false when it is not valid.
bool ProjectCorner(const Arena& arena, const CameraModel& camera, const Eigen::Isometry3d& optical_in_world,
                   const Eigen::Vector3d& corner, Eigen::Vector2d* raw, Eigen::Vector2d* undistorted);

template <typename PoseAt>
std::vector<LandmarkTruth> ProjectCornersRollingShutter(const Arena& arena, const CameraModel& camera, double stamp,
                                                        double readout, const PoseAt& pose_at) {
  constexpr int kIterations = 6;
  std::vector<LandmarkTruth> out;
  for (const Landmark* lm : arena.Landmarks()) {
    LandmarkTruth t;
    t.id = lm->id;
    bool any = false;
    for (int i = 0; i < 4; ++i) {
      double when = stamp;
      for (int k = 0; k < kIterations; ++k) {
        t.valid[i] = ProjectCorner(arena, camera, pose_at(when), lm->outer_corners[i], &t.raw[i], &t.undistorted[i]);
        const double row = std::clamp(t.raw[i].y(), 0.0, camera.height - 1.0);
        const double next = stamp + RollingShutterRowOffset(row, camera.height, readout);
        if (next == when) break;
        when = next;
      }
      any = any || t.valid[i];
    }
    if (any) out.push_back(t);
  }
  return out;
}

}  // namespace imav::sim
