// The pinhole + plumb_bob projection and its Jacobian, shared by the refinement, the covariance
// and the checks, so all three agree on what a pixel residual is.
#pragma once

#include <Eigen/Core>
#include <array>

namespace imav::pnp {

// Pixel of the camera-frame point x (distortion applied) and, if J is given, d pixel / d x (2x3).
// False when x is not in front of the camera (z <= 0) or not finite.
bool ProjectPoint(const Eigen::Matrix3d& K, const std::array<double, 5>& dist, const Eigen::Vector3d& x,
                  Eigen::Vector2d* px, Eigen::Matrix<double, 2, 3>* J = nullptr);

}  // namespace imav::pnp
