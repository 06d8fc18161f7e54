#include "imav_common/so3.h"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>

namespace imav {

Eigen::Matrix3d Hat(const Eigen::Vector3d& w) {
  Eigen::Matrix3d m;
  m << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
  return m;
}

Eigen::Vector3d Vee(const Eigen::Matrix3d& M) {
  return 0.5 * Eigen::Vector3d(M(2, 1) - M(1, 2), M(0, 2) - M(2, 0), M(1, 0) - M(0, 1));
}

Eigen::Matrix3d Exp(const Eigen::Vector3d& w) {
  const double a2 = w.squaredNorm();
  const Eigen::Matrix3d W = Hat(w);
  if (a2 < 1e-16) return Eigen::Matrix3d::Identity() + W + 0.5 * W * W;
  const double a = std::sqrt(a2);
  return Eigen::Matrix3d::Identity() + (std::sin(a) / a) * W + ((1.0 - std::cos(a)) / a2) * W * W;
}

Eigen::Quaterniond ExpQ(const Eigen::Vector3d& w) {
  const double a = w.norm();
  if (a < 1e-8) {  // second-order series: exact to machine precision at this size
    return Eigen::Quaterniond(1.0 - a * a / 8.0, 0.5 * w.x(), 0.5 * w.y(), 0.5 * w.z()).normalized();
  }
  const double s = std::sin(0.5 * a) / a;
  return Eigen::Quaterniond(std::cos(0.5 * a), s * w.x(), s * w.y(), s * w.z());
}

Eigen::Vector3d LogQ(const Eigen::Quaterniond& q_in) {
  // q and -q are the same rotation: take the one with w >= 0 so that the angle is at most pi.
  // atan2 keeps the angle accurate over the whole range, near pi included.
  const Eigen::Quaterniond q = q_in.w() < 0.0 ? Eigen::Quaterniond(-q_in.coeffs()) : q_in;
  const double n = q.vec().norm();
  if (n < 1e-12) return 2.0 * q.vec() / q.w();
  return 2.0 * std::atan2(n, q.w()) / n * q.vec();
}

Eigen::Vector3d Log(const Eigen::Matrix3d& R) { return LogQ(Eigen::Quaterniond(R)); }

Eigen::Matrix3d RightJacobianInverse(const Eigen::Vector3d& w) {
  const double a = w.norm();
  const Eigen::Matrix3d W = Hat(w);
  if (a < 1e-6) return Eigen::Matrix3d::Identity() + 0.5 * W + W * W / 12.0;
  const double c = 1.0 / (a * a) - (1.0 + std::cos(a)) / (2.0 * a * std::sin(a));
  return Eigen::Matrix3d::Identity() + 0.5 * W + c * W * W;
}

Eigen::Matrix3d LeftJacobianInverse(const Eigen::Vector3d& w) { return RightJacobianInverse(-w); }

Eigen::Matrix3d NearestRotation(const Eigen::Matrix3d& M) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

double RotationAngle(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) { return Log(A * B.transpose()).norm(); }

}  // namespace imav
