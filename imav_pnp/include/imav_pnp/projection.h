// The lens of a PnP problem is imav::CameraModel (pinhole + plumb_bob, camera_model.h): the
// refinement, the covariance and the checks project through it, so that all three agree with each
// other and with the rest of the stack on what a pixel residual is.
#pragma once

#include <Eigen/Core>
#include <array>

#include "imav_common/camera_model.h"

namespace imav::pnp {

// The camera of a problem's K and plumb_bob coefficients (k1, k2, p1, p2, k3); no image size.
inline CameraModel LensOf(const Eigen::Matrix3d& K, const std::array<double, 5>& dist) {
  CameraModel camera;
  camera.K = K;
  camera.D = dist;
  return camera;
}

}  // namespace imav::pnp
