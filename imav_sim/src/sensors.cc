#include "imav_sim/sensors.h"

#include <cmath>
#include <limits>

namespace imav::sim {
namespace {

// Noise streams (MixSeed's second argument): fixed so a stream never depends on another's use.
enum Stream : uint64_t { kImuStream = 1, kSonarStream = 2, kNavdataStream = 3, kEstimatorStream = 4 };

Eigen::Quaterniond FromRpy(const Eigen::Vector3d& rpy) {
  return Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX());
}

}  // namespace

OnboardEstimator::OnboardEstimator(const NavdataParams& params, uint64_t seed)
    : params_(params), noise_(seed, kEstimatorStream) {}

void OnboardEstimator::Advance(double dt) {
  velocity_bias_ += noise_.Vector(params_.velocity_bias_random_walk * std::sqrt(dt));
  yaw_bias_ += noise_(params_.yaw_drift_random_walk * std::sqrt(dt));
}

Eigen::Vector3d OnboardEstimator::Attitude(const BodyState& s) const {
  Eigen::Vector3d rpy = RollPitchYaw(s.orientation.toRotationMatrix());
  rpy.z() = std::remainder(rpy.z() + yaw_bias_, 2 * M_PI);
  return rpy;
}

Imu::Imu(const ImuParams& params, uint64_t seed) : params_(params), noise_(seed, kImuStream) {
  gyro_bias_ = noise_.Vector(params.gyro_turn_on_bias_sigma);
  accel_bias_ = noise_.Vector(params.accel_turn_on_bias_sigma);
}

ImuSample Imu::Sample(double stamp, const BodyState& s, const Eigen::Vector3d& accel_world,
                      const Eigen::Vector3d& attitude, double gravity) {
  const double dt = 1.0 / params_.rate;
  gyro_bias_ += noise_.Vector(params_.gyro_bias_random_walk * std::sqrt(dt));
  accel_bias_ += noise_.Vector(params_.accel_bias_random_walk * std::sqrt(dt));
  ImuSample out;
  out.stamp = stamp;
  out.gyro_sigma = params_.gyro_noise_density * std::sqrt(params_.rate);
  out.accel_sigma = params_.accel_noise_density * std::sqrt(params_.rate);
  out.angular_velocity = s.angular_velocity + gyro_bias_ + noise_.Vector(out.gyro_sigma);
  const Eigen::Vector3d specific_force_world = accel_world + Eigen::Vector3d(0, 0, gravity);
  out.linear_acceleration = s.orientation.conjugate() * specific_force_world + accel_bias_ + noise_.Vector(out.accel_sigma);
  out.orientation = FromRpy(attitude);
  return out;
}

Sonar::Sonar(const SonarParams& params, uint64_t seed) : params_(params), noise_(seed, kSonarStream) {}

SonarSample Sonar::Sample(double stamp, const BodyState& s) {
  SonarSample out;
  out.stamp = stamp;
  const Eigen::Vector3d down = s.orientation * Eigen::Vector3d(0, 0, -1);
  const double inf = std::numeric_limits<double>::infinity();
  if (down.z() >= -1e-6) {
    out.range = inf;  // pointing at or above the horizon: no echo
    return out;
  }
  const double range = s.position.z() / -down.z() + noise_(params_.noise_sigma);
  out.range = range < params_.min_range ? -inf : range > params_.max_range ? inf : range;
  return out;
}

Navdata::Navdata(const NavdataParams& params, uint64_t seed) : params_(params), noise_(seed, kNavdataStream) {}

NavdataSample Navdata::Sample(double stamp, const BodyState& s, FlightState state, const OnboardEstimator& estimator,
                              const ImuSample& last_imu, double battery_percent) {
  NavdataSample out;
  out.stamp = stamp;
  out.state = state;
  out.battery_percent = battery_percent;
  out.rpy = estimator.Attitude(s);
  out.rpy.x() += noise_(params_.attitude_noise_sigma);
  out.rpy.y() += noise_(params_.attitude_noise_sigma);
  out.altitude = std::max(0.0, s.position.z() + noise_(params_.altitude_noise_sigma));
  out.velocity_body = estimator.VelocityBody(s) + noise_.Vector(params_.velocity_noise_sigma);
  out.specific_force_body = last_imu.linear_acceleration;
  return out;
}

}  // namespace imav::sim
