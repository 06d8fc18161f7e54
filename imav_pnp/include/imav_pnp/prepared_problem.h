// A PnpProblem checked and conditioned once, shared by every solver.
//
// Object points are expressed in a centred local frame (origin at their centroid, axes along
// their principal directions, z the plane normal for coplanar points), so no solver ever sees
// world coordinates hundreds of metres from the origin; solvers return poses in that frame and the
// dispatcher maps them back. Image points are undistorted once.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>

#include "imav_common/camera_model.h"
#include "imav_pnp/pnp.h"

namespace imav::pnp {

// x_cam = R X_local + t.
struct Pose {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
};

struct PreparedProblem {
  int n = 0;
  CameraModel camera;  // the problem's K and plumb_bob (projection.h)
  Eigen::Matrix3Xd object_local;  // local frame: X_obj = local_R X_local + local_origin
  Eigen::Matrix3d local_R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d local_origin = Eigen::Vector3d::Zero();
  Eigen::Matrix2Xd image_px;    // as given (distorted)
  Eigen::Matrix2Xd ideal_px;    // undistorted, pixels of the same K
  Eigen::Matrix2Xd normalised;  // undistorted, x/z and y/z
  Eigen::Matrix3Xd bearings;    // unit rays of the normalised points
  Eigen::VectorXd weight;       // 1 / sigma^2 per point (px^-2), or 1 without sigmas
  bool has_sigma = false;
  bool coplanar = false;
  double out_of_plane = 0.0;    // RMS distance from the best plane / RMS in-plane spread
  std::optional<PosePrior> prior;  // object frame, as given
  Matrix6d prior_information = Matrix6d::Zero();  // object frame, rotation then translation

  // Local-frame pose to the object frame, and the Jacobian d(w, t)_obj / d(w, t)_local.
  Pose ToObject(const Pose& local) const;
  Pose ToLocal(const Pose& object) const;
  Matrix6d LocalToObjectJacobian(const Pose& local) const;
};

// Empty string when the problem is usable, else the reason it is not. Points whose out_of_plane
// is below coplanar_tolerance count as coplanar.
std::string Prepare(const PnpProblem& problem, double coplanar_tolerance, PreparedProblem* out);

}  // namespace imav::pnp
