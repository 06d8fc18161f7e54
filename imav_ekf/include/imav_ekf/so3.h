// Rotation helpers on SO(3) with Hamilton quaternions (Eigen's convention: q = w + xi + yj + zk,
// v' = q v q*). Exp maps a rotation vector w (axis * angle, rad) to the unit quaternion
// (cos(|w|/2), sin(|w|/2) w/|w|); Log is its inverse with the angle in [0, pi].
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace imav::ekf {

// [w]x, so that Hat(a) * b = a.cross(b).
inline Eigen::Matrix3d Hat(const Eigen::Vector3d& w) {
  Eigen::Matrix3d m;
  m << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
  return m;
}

inline Eigen::Quaterniond ExpQ(const Eigen::Vector3d& w) {
  const double angle = w.norm();
  if (angle < 1e-8) {  // second-order series: exact to machine precision at this size
    return Eigen::Quaterniond(1.0 - angle * angle / 8.0, 0.5 * w.x(), 0.5 * w.y(), 0.5 * w.z()).normalized();
  }
  const double s = std::sin(0.5 * angle) / angle;
  return Eigen::Quaterniond(std::cos(0.5 * angle), s * w.x(), s * w.y(), s * w.z());
}

inline Eigen::Vector3d LogQ(const Eigen::Quaterniond& q_in) {
  // q and -q are the same rotation: take the one with w >= 0 so the angle is at most pi.
  const Eigen::Quaterniond q = q_in.w() < 0.0 ? Eigen::Quaterniond(-q_in.coeffs()) : q_in;
  const double n = q.vec().norm();
  if (n < 1e-12) return 2.0 * q.vec() / q.w();
  return 2.0 * std::atan2(n, q.w()) / n * q.vec();
}

// Inverse right Jacobian of SO(3): Log(Exp(r) Exp(d)) = r + Jr^-1(r) d + O(|d|^2), with
// Jr^-1(r) = I + [r]x / 2 + (1/a^2 - (1 + cos a) / (2 a sin a)) [r]x^2, a = |r|.
inline Eigen::Matrix3d RightJacobianInverse(const Eigen::Vector3d& r) {
  const double a = r.norm();
  const Eigen::Matrix3d K = Hat(r);
  if (a < 1e-6) return Eigen::Matrix3d::Identity() + 0.5 * K + K * K / 12.0;
  const double c = 1.0 / (a * a) - (1.0 + std::cos(a)) / (2.0 * a * std::sin(a));
  return Eigen::Matrix3d::Identity() + 0.5 * K + c * K * K;
}

}  // namespace imav::ekf
