#include "imav_sim/sensors.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace imav::sim {
namespace {

// Noise streams (MixSeed's second argument): fixed so a stream never depends on another's use.
enum Stream : uint64_t { kImuStream = 1, kSonarStream = 2, kNavdataStream = 3, kEstimatorStream = 4,
                         kImuUnitStream = 5, kSonarEdgeStream = 6 };

Eigen::Quaterniond FromRpy(const Eigen::Vector3d& rpy) {
  return Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX());
}

}  // namespace

OnboardEstimator::OnboardEstimator(const NavdataParams& params, uint64_t seed)
    : params_(params), noise_(seed, kEstimatorStream) {}

// The optical flow's error grows with height (NavdataParams::velocity_noise_height).
static double HeightFactor(const NavdataParams& p, double height) {
  return p.velocity_noise_height > 0 ? 1.0 + std::max(0.0, height) / p.velocity_noise_height : 1.0;
}

void OnboardEstimator::Advance(double dt, double height) {
  velocity_bias_ += noise_.Vector(HeightFactor(params_, height) * params_.velocity_bias_random_walk * std::sqrt(dt));
  yaw_bias_ += noise_(params_.yaw_drift_random_walk * std::sqrt(dt));
}

Eigen::Vector3d OnboardEstimator::Attitude(const BodyState& s) const {
  Eigen::Vector3d rpy = RollPitchYaw(s.orientation.toRotationMatrix());
  rpy.z() = std::remainder(rpy.z() + yaw_bias_, 2 * M_PI);
  return rpy;
}

Imu::Imu(const ImuParams& params, uint64_t seed) : params_(params), unit_(params), noise_(seed, kImuStream) {
  if (params.unit_spread > 0) {
    // This unit's own figures, from a stream of their own (a seed with no spread draws nothing).
    std::mt19937_64 unit(MixSeed(seed, kImuUnitStream));
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const auto spread = [&] { return 1.0 + params.unit_spread * u(unit); };
    unit_.gyro_noise_density *= spread();
    unit_.accel_noise_density *= spread();
    unit_.gyro_bias_random_walk *= spread();
    unit_.accel_bias_random_walk *= spread();
    unit_.gyro_turn_on_bias_sigma *= spread();
    unit_.accel_turn_on_bias_sigma *= spread();
    unit_.vibration_gyro *= spread();
    unit_.vibration_accel *= spread();
    unit_.vibration_frequency *= 1.0 + 0.1 * u(unit);
    for (int i = 0; i < 3; ++i) {
      gyro_phase_[i] = M_PI * u(unit);
      accel_phase_[i] = M_PI * u(unit);
    }
  }
  vibration_frequency_ = unit_.vibration_frequency;
  gyro_bias_ = noise_.Vector(unit_.gyro_turn_on_bias_sigma);
  accel_bias_ = noise_.Vector(unit_.accel_turn_on_bias_sigma);
}

ImuSample Imu::Sample(double stamp, const BodyState& s, const Eigen::Vector3d& accel_world,
                      const Eigen::Vector3d& attitude, double gravity, bool motors_on) {
  const double dt = 1.0 / unit_.rate;
  const double sampled_at = unit_.internal_rate > 0 ? unit_.internal_rate : unit_.rate;
  gyro_bias_ += noise_.Vector(unit_.gyro_bias_random_walk * std::sqrt(dt));
  accel_bias_ += noise_.Vector(unit_.accel_bias_random_walk * std::sqrt(dt));
  ImuSample out;
  out.stamp = stamp;
  out.gyro_sigma = unit_.gyro_noise_density * std::sqrt(sampled_at);
  out.accel_sigma = unit_.accel_noise_density * std::sqrt(sampled_at);
  out.angular_velocity = s.angular_velocity + gyro_bias_ + noise_.Vector(out.gyro_sigma);
  const Eigen::Vector3d specific_force_world = accel_world + Eigen::Vector3d(0, 0, gravity);
  out.linear_acceleration = s.orientation.conjugate() * specific_force_world + accel_bias_ + noise_.Vector(out.accel_sigma);
  if (motors_on && (unit_.vibration_gyro > 0 || unit_.vibration_accel > 0)) {
    const double w = 2.0 * M_PI * vibration_frequency_ * stamp;
    for (int i = 0; i < 3; ++i) {
      out.angular_velocity[i] += unit_.vibration_gyro * std::sin(w + gyro_phase_[i]);
      out.linear_acceleration[i] += unit_.vibration_accel * std::sin(w + accel_phase_[i]);
    }
  }
  out.orientation = FromRpy(attitude);
  return out;
}

Sonar::Sonar(const SonarParams& params, uint64_t seed, std::vector<Box> solids)
    : params_(params), noise_(seed, kSonarStream), solids_(std::move(solids)), edge_rng_(MixSeed(seed, kSonarEdgeStream)) {}

namespace {

// What the cone's footprint (a disk of `radius` about (x, y)) sees under z: the highest surface
// reaching into it (the floor, z = 0, or a solid's top), and whether that surface fills the whole
// disk (else the cone straddles an edge).
struct Footprint {
  double highest = 0.0;
  bool edge = false;
};

Footprint UnderFootprint(const std::vector<Box>& solids, double x, double y, double radius, double z) {
  Footprint f;
  for (const Box& b : solids) {
    if (b.max.z() > z) continue;  // not below the sensor
    const double dx = std::max({b.min.x() - x, 0.0, x - b.max.x()});
    const double dy = std::max({b.min.y() - y, 0.0, y - b.max.y()});
    if (std::hypot(dx, dy) > radius || b.max.z() <= f.highest) continue;
    f.highest = b.max.z();
    f.edge = x - radius < b.min.x() || x + radius > b.max.x() || y - radius < b.min.y() || y + radius > b.max.y();
  }
  return f;
}

}  // namespace

SonarSample Sonar::Sample(double stamp, const BodyState& s) {
  SonarSample out;
  out.stamp = stamp;
  const Eigen::Vector3d down = s.orientation * Eigen::Vector3d(0, 0, -1);
  const double inf = std::numeric_limits<double>::infinity();
  if (down.z() >= -1e-6) {
    out.range = inf;  // pointing at or above the horizon: no echo
    return out;
  }
  double range = s.position.z() / -down.z();
  if (params_.solids) {
    // The first echo comes from the highest surface in the cone's footprint; over an edge (that
    // surface fills only part of it) none comes back edge_dropout of the time.
    const Eigen::Vector3d hit = s.position + range * down;
    const Footprint f = UnderFootprint(solids_, hit.x(), hit.y(), range * std::tan(params_.field_of_view / 2),
                                       s.position.z());
    if (f.edge && std::uniform_real_distribution<double>(0, 1)(edge_rng_) < params_.edge_dropout) {
      out.range = inf;  // REP-117: no echo
      return out;
    }
    range = (s.position.z() - f.highest) / -down.z();
  }
  range += noise_(params_.noise_sigma);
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
  out.velocity_body = estimator.VelocityBody(s) +
                      noise_.Vector(HeightFactor(params_, s.position.z()) * params_.velocity_noise_sigma);
  out.specific_force_body = last_imu.linear_acceleration;
  return out;
}

}  // namespace imav::sim
