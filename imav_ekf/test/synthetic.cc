#include "synthetic.h"

#include <algorithm>
#include <cmath>

#include "imav_common/so3.h"

namespace imav::ekf::test {
namespace {

// a sin(w t + phase) and its first two derivatives.
struct Sine {
  double a, w, phase, offset;
  double f(double t) const { return offset + a * std::sin(w * t + phase); }
  double d(double t) const { return a * w * std::cos(w * t + phase); }
  double dd(double t) const { return -a * w * w * std::sin(w * t + phase); }
};

constexpr Sine kX{1.5, 0.6, 0.0, 0.0};
constexpr Sine kY{1.0, 0.8, 0.5, 0.0};
constexpr Sine kZ{0.3, 1.1, 0.0, 1.5};
constexpr Sine kRoll{0.15, 1.3, 0.0, 0.0};
constexpr Sine kPitch{0.12, 1.7, 0.3, 0.0};
constexpr Sine kYaw{0.8, 0.35, 0.0, 0.2};

Eigen::Vector3d Gaussian3(std::mt19937_64& rng, double sigma) {
  std::normal_distribution<double> n(0.0, sigma);
  return Eigen::Vector3d(n(rng), n(rng), n(rng));
}

}  // namespace

Truth TrajectoryAt(double t, double gravity) {
  Truth s;
  s.t = t;
  s.x.p = Eigen::Vector3d(kX.f(t), kY.f(t), kZ.f(t));
  s.x.v = Eigen::Vector3d(kX.d(t), kY.d(t), kZ.d(t));
  const Eigen::Vector3d a(kX.dd(t), kY.dd(t), kZ.dd(t));
  const double r = kRoll.f(t), p = kPitch.f(t), y = kYaw.f(t);
  const double rd = kRoll.d(t), pd = kPitch.d(t), yd = kYaw.d(t);
  s.x.q = (Eigen::AngleAxisd(y, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(p, Eigen::Vector3d::UnitY()) *
           Eigen::AngleAxisd(r, Eigen::Vector3d::UnitX()))
              .normalized();
  // Body rates of ZYX Euler angles.
  s.omega_body = Eigen::Vector3d(rd - yd * std::sin(p), pd * std::cos(r) + yd * std::cos(p) * std::sin(r),
                                 -pd * std::sin(r) + yd * std::cos(p) * std::cos(r));
  s.force_body = s.x.q.conjugate() * (a + Eigen::Vector3d(0.0, 0.0, gravity));
  return s;
}

Eigen::Matrix<double, 9, 1> Error9(const NominalState& estimate, const NominalState& truth) {
  Eigen::Matrix<double, 9, 1> e;
  e.segment<3>(0) = truth.p - estimate.p;
  e.segment<3>(3) = truth.v - estimate.v;
  e.segment<3>(6) = LogQ(estimate.q.conjugate() * truth.q);
  return e;
}

Run MakeRun(double duration, const SensorConfig& cfg, unsigned seed) {
  std::mt19937_64 rng(seed);
  const FilterParams defaults;
  const ImuNoise& noise = defaults.imu;
  const double dt = 1.0 / cfg.imu_rate;
  Run run;
  Eigen::Vector3d bg = cfg.gyro_bias0, ba = cfg.accel_bias0, bv = cfg.velocity_bias0;
  std::mt19937_64 bias_rng(seed ^ 0x5bd1e995u);
  const int n_imu = static_cast<int>(std::round(duration * cfg.imu_rate));
  const double t0 = 1.0;  // stamps start away from zero, as sim time does after a first tick
  for (int k = 0; k <= n_imu; ++k) {
    Truth truth = TrajectoryAt(t0 + k * dt);
    truth.x.bg = bg;
    truth.x.ba = ba;
    truth.x.bv = bv;
    Event e;
    e.arrival = truth.t;
    e.kind = Event::kImu;
    e.imu.t = truth.t;
    const double k_noise = cfg.imu_noise_scale;
    e.imu.gyro = truth.omega_body + bg + Gaussian3(rng, k_noise * noise.gyro_noise_density / std::sqrt(dt));
    e.imu.accel = truth.force_body + ba + Gaussian3(rng, k_noise * noise.accel_noise_density / std::sqrt(dt));
    run.events.push_back(e);
    run.truth.push_back(truth);
    bg += Gaussian3(rng, noise.gyro_bias_random_walk * std::sqrt(dt));
    ba += Gaussian3(rng, noise.accel_bias_random_walk * std::sqrt(dt));
    if (cfg.velocity_bias_random_walk > 0.0) bv += Gaussian3(bias_rng, cfg.velocity_bias_random_walk * std::sqrt(dt));
  }
  const double t_end = t0 + n_imu * dt;
  std::uniform_real_distribution<double> delay(cfg.pose_delay_min, cfg.pose_delay_max);
  std::mt19937_64 offset_rng(seed ^ 0x27d4eb2fu);
  const double sc = cfg.pose_position_correlated_sigma;
  const double phi = std::exp(-1.0 / (cfg.pose_rate * cfg.pose_correlation_time));
  Eigen::Vector3d offset = sc > 0.0 ? Gaussian3(offset_rng, sc) : Eigen::Vector3d::Zero();  // stationary start
  for (int j = 1; t0 + j / cfg.pose_rate <= t_end; ++j) {
    if (sc > 0.0) offset = phi * offset + Gaussian3(offset_rng, sc * std::sqrt(1.0 - phi * phi));
    const double t = t0 + j / cfg.pose_rate;
    const Truth truth = TrajectoryAt(t);
    Event e;
    e.kind = Event::kPose;
    e.arrival = t + delay(rng);
    e.pose.t = t;
    e.pose.range = cfg.pose_range;
    e.pose.p = truth.x.p + offset + Gaussian3(rng, cfg.pose_position_sigma);
    e.pose.q = (ExpQ(Gaussian3(rng, cfg.pose_orientation_sigma)) * truth.x.q).normalized();
    e.pose.cov.setZero();
    e.pose.cov.diagonal() << Eigen::Vector3d::Constant(cfg.pose_position_sigma * cfg.pose_position_sigma),
        Eigen::Vector3d::Constant(cfg.pose_orientation_sigma * cfg.pose_orientation_sigma);
    if (t >= cfg.no_pose_from && t < cfg.no_pose_to) continue;
    run.events.push_back(e);
  }
  std::normal_distribution<double> unit(0.0, 1.0);
  for (int j = 1; cfg.altitude_rate > 0.0 && t0 + j / cfg.altitude_rate <= t_end; ++j) {
    const double t = t0 + j / cfg.altitude_rate;
    const Truth truth = TrajectoryAt(t);
    Event e;
    e.kind = Event::kAltitude;
    e.arrival = t;
    e.altitude.t = t;
    e.altitude.range = truth.x.p.z() / truth.x.q.toRotationMatrix()(2, 2) + cfg.altitude_sigma * unit(rng);
    run.events.push_back(e);
  }
  for (int j = 1; cfg.velocity_rate > 0.0 && t0 + j / cfg.velocity_rate <= t_end; ++j) {
    const double t = t0 + j / cfg.velocity_rate;
    const Truth truth = TrajectoryAt(t);
    Event e;
    e.kind = Event::kVelocity;
    e.arrival = t + cfg.velocity_delay;
    e.velocity.t = t;
    const size_t k = std::min(run.truth.size() - 1, static_cast<size_t>(std::lround((t - t0) * cfg.imu_rate)));
    e.velocity.v_body = truth.x.q.conjugate() * truth.x.v + run.truth[k].x.bv + Gaussian3(rng, cfg.velocity_sigma);
    run.events.push_back(e);
  }
  std::stable_sort(run.events.begin(), run.events.end(), [](const Event& a, const Event& b) {
    if (a.arrival != b.arrival) return a.arrival < b.arrival;
    return a.kind < b.kind;
  });
  return run;
}

InputReport Feed(Ekf& ekf, const Event& e) {
  switch (e.kind) {
    case Event::kImu: return ekf.AddImu(e.imu);
    case Event::kPose: return ekf.AddPose(e.pose);
    case Event::kAltitude: return ekf.AddAltitude(e.altitude);
    case Event::kVelocity: return ekf.AddVelocity(e.velocity);
  }
  return {};
}

void Drive(Ekf& ekf, const Run& run, const std::function<void(const Truth&, const Ekf&)>& after_imu) {
  size_t k = 0;
  for (const Event& e : run.events) {
    Feed(ekf, e);
    if (e.kind == Event::kImu) after_imu(run.truth[k++], ekf);
  }
}

FilterParams MatchingParams(const SensorConfig& cfg) {
  FilterParams p;
  p.altitude.enabled = cfg.altitude_rate > 0.0;
  p.altitude.sigma = cfg.altitude_sigma;
  p.velocity.enabled = cfg.velocity_rate > 0.0;
  p.velocity.sigma = cfg.velocity_sigma;
  p.velocity.bias_random_walk = cfg.velocity_bias_random_walk;
  p.velocity.bias_sigma = cfg.velocity_bias_sigma;
  p.pose.position_sigma_correlated = cfg.pose_position_correlated_sigma;
  p.pose.correlation_time = cfg.pose_correlation_time;
  return p;
}

double ChiSquareQuantile(double p, double k) {
  // Standard normal quantile by bisection on the CDF 0.5 erfc(-z / sqrt 2).
  double lo = -10.0, hi = 10.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p ? lo : hi) = mid;
  }
  const double z = 0.5 * (lo + hi);
  const double h = 2.0 / (9.0 * k);
  return k * std::pow(1.0 - h + z * std::sqrt(h), 3);
}

}  // namespace imav::ekf::test
