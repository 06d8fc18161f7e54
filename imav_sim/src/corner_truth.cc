#include "imav_sim/corner_truth.h"

namespace imav::sim {

std::vector<LandmarkTruth> ProjectCorners(const Arena& arena, const CameraModel& camera,
                                          const Eigen::Isometry3d& optical_in_world) {
  std::vector<LandmarkTruth> out;
  const Eigen::Isometry3d world_to_optical = optical_in_world.inverse();
  // The frames are painted on the façade's outside: from behind the façade plane they are hidden.
  const bool outside = optical_in_world.translation().x() < arena.FacadeX();
  for (const Landmark* lm : arena.Landmarks()) {
    LandmarkTruth t;
    t.id = lm->id;
    bool any = false;
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d p = world_to_optical * lm->outer_corners[i];
      Eigen::Vector2d px(0, 0);
      // Project refuses points behind the camera; also refuse those at grazing angles where the
      // distortion polynomial folds back (normalised radius far outside the field of view).
      const bool in_front = p.z() > 1e-6 && p.head<2>().norm() / p.z() < 2.0;
      const bool ok = in_front && camera.Project(p, &px) && camera.InImage(px);
      t.valid[i] = ok && outside;
      t.raw[i] = px;
      t.undistorted[i] = in_front ? camera.NormalisedToPixel(p.head<2>() / p.z()) : Eigen::Vector2d(0, 0);
      any = any || t.valid[i];
    }
    if (any) out.push_back(t);
  }
  return out;
}

bool ProjectCorner(const Arena& arena, const CameraModel& camera, const Eigen::Isometry3d& optical_in_world,
                   const Eigen::Vector3d& corner, Eigen::Vector2d* raw, Eigen::Vector2d* undistorted) {
  // As ProjectCorners does it, for one corner.
  const Eigen::Vector3d p = optical_in_world.inverse() * corner;
  const bool outside = optical_in_world.translation().x() < arena.FacadeX();
  *raw = Eigen::Vector2d(0, 0);
  const bool in_front = p.z() > 1e-6 && p.head<2>().norm() / p.z() < 2.0;
  const bool ok = in_front && camera.Project(p, raw) && camera.InImage(*raw);
  *undistorted = in_front ? camera.NormalisedToPixel(p.head<2>() / p.z()) : Eigen::Vector2d(0, 0);
  return ok && outside;
}

}  // namespace imav::sim
