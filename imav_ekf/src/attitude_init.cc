#include "imav_ekf/attitude_init.h"

#include <cmath>

namespace imav::ekf {

bool MeanForceAtRest(const std::deque<ImuSample>& imu, double t_end, const InitParams& cfg, double gravity,
                     Eigen::Vector3d* mean_force) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int n = 0;
  for (const ImuSample& s : imu) {
    if (s.t < t_end - cfg.at_rest_window || s.t > t_end) continue;
    if (s.gyro.norm() > cfg.at_rest_gyro_max) return false;
    sum += s.accel;
    ++n;
  }
  if (n < 5) return false;
  const Eigen::Vector3d mean = sum / n;
  if (std::abs(mean.norm() - gravity) > cfg.at_rest_accel_tolerance) return false;
  // The spread as a standard deviation per axis, not sample by sample: a noisy unit at rest has
  // single samples far out, a moving body a spread that stays wide.
  double spread2 = 0.0;
  for (const ImuSample& s : imu) {
    if (s.t < t_end - cfg.at_rest_window || s.t > t_end) continue;
    spread2 += (s.accel - mean).squaredNorm();
  }
  if (std::sqrt(spread2 / (3.0 * n)) > cfg.at_rest_accel_tolerance) return false;
  *mean_force = mean;
  return true;
}

Eigen::Quaterniond LevelledAttitude(const Eigen::Vector3d& f, double yaw) {
  const double roll = std::atan2(f.y(), f.z());
  const double pitch = std::atan2(-f.x(), std::hypot(f.y(), f.z()));
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .normalized();
}

double YawOf(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d R = q.toRotationMatrix();
  return std::atan2(R(1, 0), R(0, 0));
}

}  // namespace imav::ekf
