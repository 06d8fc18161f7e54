#include "imav_ekf/measurements.h"

#include <cmath>

#include <Eigen/Cholesky>
#include <sstream>

namespace imav::ekf {
namespace {

std::string Text(const std::ostringstream& s) { return s.str(); }

}  // namespace

std::string CheckImu(const ImuSample& s) {
  if (!std::isfinite(s.t)) return "IMU stamp is not finite";
  if (!s.gyro.allFinite()) return "IMU angular velocity is not finite";
  if (!s.accel.allFinite()) return "IMU linear acceleration is not finite";
  return {};
}

std::string CheckPose(PoseMeasurement& m) {
  if (!std::isfinite(m.t)) return "pose stamp is not finite";
  if (!m.p.allFinite()) return "pose position is not finite";
  if (!m.q.coeffs().allFinite()) return "pose quaternion is not finite";
  const double norm = m.q.norm();
  if (std::abs(norm - 1.0) > 1e-3) {
    std::ostringstream s;
    s << "pose quaternion has norm " << norm << ", not 1";
    return Text(s);
  }
  m.q.normalize();
  if (!(std::isfinite(m.range) && m.range >= 0.0)) return "pose range is not a finite distance >= 0";
  if (!m.cov.allFinite()) return "pose covariance is not finite";
  for (int i = 0; i < 6; ++i) {
    if (m.cov(i, i) <= 0.0) {
      std::ostringstream s;
      s << "pose covariance has variance " << m.cov(i, i) << " <= 0 on axis " << i;
      return Text(s);
    }
  }
  const double asym = (m.cov - m.cov.transpose()).cwiseAbs().maxCoeff();
  if (asym > 1e-9 * m.cov.cwiseAbs().maxCoeff()) return "pose covariance is not symmetric";
  // Positive diagonal and symmetric is not enough: the matrix must be positive definite, which its
  // Cholesky factorisation tells (in units of the diagonal, so that metres and radians weigh alike).
  const Eigen::Matrix<double, 6, 1> scale = m.cov.diagonal().cwiseSqrt().cwiseInverse();
  const Matrix6d correlation = scale.asDiagonal() * m.cov * scale.asDiagonal();
  const Eigen::LLT<Matrix6d> llt(correlation);
  if (llt.info() != Eigen::Success || !(llt.matrixL().toDenseMatrix().diagonal().minCoeff() > 1e-6)) {
    return "pose covariance is not positive definite (its correlations admit no Cholesky factor)";
  }
  return {};
}

std::string CheckAltitude(const AltitudeMeasurement& m, const AltitudeInput& cfg) {
  if (!std::isfinite(m.t)) return "altitude stamp is not finite";
  if (!std::isfinite(m.range)) return "altitude range is not finite";
  if (m.range < cfg.min_range || m.range > cfg.max_range) {
    std::ostringstream s;
    s << "altitude range " << m.range << " m is outside the valid [" << cfg.min_range << ", " << cfg.max_range
      << "] m";
    return Text(s);
  }
  return {};
}

std::string CheckVelocity(const VelocityMeasurement& m) {
  if (!std::isfinite(m.t)) return "velocity stamp is not finite";
  if (!m.v_body.allFinite()) return "velocity is not finite";
  return {};
}

}  // namespace imav::ekf
