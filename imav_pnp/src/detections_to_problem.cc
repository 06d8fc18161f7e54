#include "imav_pnp/detections_to_problem.h"

#include <cmath>

namespace imav::pnp {

DetectionPoints CollectPoints(const imav_msgs::LandmarkDetections& detections, const Arena& arena) {
  DetectionPoints out;
  for (const auto& landmark : detections.landmarks) {
    const Landmark* known = nullptr;
    for (const Landmark* l : arena.Landmarks()) {
      if (l->id == landmark.id) known = l;
    }
    if (!known) {
      out.skipped.push_back("landmark '" + landmark.id + "': not in the arena");
      continue;
    }
    for (int k = 0; k < 4; ++k) {
      const std::string corner = "landmark '" + landmark.id + "' corner " + std::to_string(k);
      if (!landmark.corner_valid[k]) continue;
      const Eigen::Vector2d px(landmark.corners_raw[2 * k], landmark.corners_raw[2 * k + 1]);
      const double sigma = landmark.sigma_px[k];
      if (!px.allFinite()) {
        out.skipped.push_back(corner + ": non-finite pixel");
      } else if (!std::isfinite(sigma) || !(sigma > 0.0)) {
        out.skipped.push_back(corner + ": sigma_px must be positive and finite");
      } else {
        out.object_points.push_back(known->outer_corners[k]);
        out.image_points.push_back(px);
        out.sigma_px.push_back(sigma);
      }
    }
  }
  return out;
}

}  // namespace imav::pnp
