#include "imav_sim/render/sensor_noise.h"

#include <cmath>

namespace imav::sim {
namespace {

// The standard normal quantile: bisection on the CDF (only run when a table is built).
double NormalQuantile(double p) {
  double lo = -10.0, hi = 10.0;
  for (int i = 0; i < 80; ++i) {
    const double mid = 0.5 * (lo + hi);
    (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

SensorNoise::SensorNoise(double sigma) : sigma_(sigma) {
  std::array<double, 4096> q{};
  double variance = 0.0;
  for (size_t i = 0; i < q.size(); ++i) {
    q[i] = NormalQuantile((static_cast<double>(i) + 0.5) / static_cast<double>(q.size()));
    variance += q[i] * q[i] / static_cast<double>(q.size());
  }
  const double scale = sigma * std::ldexp(1.0, kFracBits) / std::sqrt(variance);
  for (size_t i = 0; i < q.size(); ++i) table_[i] = static_cast<int32_t>(std::lround(q[i] * scale));
}

}  // namespace imav::sim
