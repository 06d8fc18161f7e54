// The pinhole + plumb_bob projection and its Jacobian, shared by the refinement, the covariance
// and the checks, so all three agree on what a pixel residual is.
#pragma once

#include <Eigen/Core>
#include <array>

namespace imav::pnp {

// Pixel of the camera-frame point p (distortion applied) and, if J is given, d pixel / d p (2x3).
// False when p is not in front of the camera (z <= 0) or not finite. Inline: it is the inner
// loop of the refinement.
inline bool ProjectPoint(const Eigen::Matrix3d& K, const std::array<double, 5>& D, const Eigen::Vector3d& p,
                         Eigen::Vector2d* px, Eigen::Matrix<double, 2, 3>* J = nullptr) {
  if (!(p.z() > 0.0) || !p.allFinite()) return false;
  const double iz = 1.0 / p.z();
  const double x = p.x() * iz, y = p.y() * iz;
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (D[0] + r2 * (D[1] + r2 * D[4]));
  const double xd = x * radial + 2.0 * D[2] * x * y + D[3] * (r2 + 2.0 * x * x);
  const double yd = y * radial + D[2] * (r2 + 2.0 * y * y) + 2.0 * D[3] * x * y;
  *px << K(0, 0) * xd + K(0, 1) * yd + K(0, 2), K(1, 1) * yd + K(1, 2);
  if (J) {
    const double dr = D[0] + r2 * (2.0 * D[1] + 3.0 * r2 * D[4]);  // d radial / d r2
    Eigen::Matrix2d Jd;  // d (xd, yd) / d (x, y)
    Jd(0, 0) = radial + 2.0 * x * x * dr + 2.0 * D[2] * y + 6.0 * D[3] * x;
    Jd(0, 1) = 2.0 * x * y * dr + 2.0 * D[2] * x + 2.0 * D[3] * y;
    Jd(1, 0) = Jd(0, 1);
    Jd(1, 1) = radial + 2.0 * y * y * dr + 6.0 * D[2] * y + 2.0 * D[3] * x;
    Eigen::Matrix2d Kp;
    Kp << K(0, 0), K(0, 1), 0.0, K(1, 1);
    Eigen::Matrix<double, 2, 3> Jn;  // d (x, y) / d p
    Jn << iz, 0.0, -x * iz, 0.0, iz, -y * iz;
    *J = Kp * Jd * Jn;
  }
  return true;
}


}  // namespace imav::pnp
