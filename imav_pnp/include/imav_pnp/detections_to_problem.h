// Glue: the detector's message to a PnpProblem (ROS types; the core stays ROS-free).
//
// Image points are corners_raw (pixels of the image as received) and go with the camera_info's
// distortion, so the residuals the refinement whitens with sigma_px are in the pixels the
// detector measured. Only corners with corner_valid, finite coordinates and a positive finite
// sigma are used; object points are the arena landmark's outer_corners in the same TL, TR, BR, BL
// order.
#pragma once

#include <imav_msgs/LandmarkDetections.h>

#include <string>

#include "imav_common/arena.h"
#include "imav_pnp/pnp.h"

namespace imav::pnp {

struct DetectionPoints {
  std::vector<Eigen::Vector3d> object_points;
  std::vector<Eigen::Vector2d> image_points;
  std::vector<double> sigma_px;
  std::vector<std::string> skipped;  // what was left out and why, e.g. "landmark 'roof': not in the arena"
};

DetectionPoints CollectPoints(const imav_msgs::LandmarkDetections& detections, const Arena& arena);

}  // namespace imav::pnp
