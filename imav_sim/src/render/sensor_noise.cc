#include "imav_sim/render/sensor_noise.h"

#include <array>
#include <cmath>

namespace imav::sim {
namespace {

constexpr uint64_t kPoolSeed = 0x1A2B3C4D5E6F7081ull;  // one pool for every sigma and run
constexpr double kPi = 3.14159265358979323846;

}  // namespace

SensorNoise::SensorNoise(double sigma) : sigma_(sigma) {
  // Standard normal draws, channel-major: Box-Muller on pairs of 53-bit uniforms in (0, 1).
  std::vector<double> g(3 * kPoolPixels);
  uint64_t draw = 0;
  auto uniform = [&draw] { return (static_cast<double>(MixSeed(kPoolSeed, draw++) >> 11) + 0.5) * 0x1p-53; };
  for (size_t i = 0; i < g.size(); i += 2) {
    const double radius = std::sqrt(-2.0 * std::log(uniform())), angle = 2.0 * kPi * uniform();
    g[i] = radius * std::cos(angle);
    g[i + 1] = radius * std::sin(angle);
  }
  // Each channel to zero mean, then Gram-Schmidt: exactly uncorrelated channels, each of variance sigma^2.
  std::array<double*, 3> channel = {g.data(), g.data() + kPoolPixels, g.data() + 2 * kPoolPixels};
  auto dot = [](const double* a, const double* b) {
    double sum = 0.0;
    for (size_t i = 0; i < kPoolPixels; ++i) sum += a[i] * b[i];
    return sum;
  };
  for (size_t c = 0; c < 3; ++c) {
    double mean = 0.0;
    for (size_t i = 0; i < kPoolPixels; ++i) mean += channel[c][i] / kPoolPixels;
    for (size_t i = 0; i < kPoolPixels; ++i) channel[c][i] -= mean;
    for (size_t p = 0; p < c; ++p) {
      const double along = dot(channel[c], channel[p]);  // channel[p] has unit norm
      for (size_t i = 0; i < kPoolPixels; ++i) channel[c][i] -= along * channel[p][i];
    }
    const double norm = std::sqrt(dot(channel[c], channel[c]));
    for (size_t i = 0; i < kPoolPixels; ++i) channel[c][i] /= norm;
  }
  // Unit-norm channels have variance 1 / kPoolPixels.
  const double scale = sigma * std::ldexp(1.0, kFracBits) * std::sqrt(double(kPoolPixels));
  pool_.assign(4 * (kPoolPixels + kRunPixels - 1), 0);
  for (size_t i = 0; i < kPoolPixels + kRunPixels - 1; ++i) {
    for (size_t c = 0; c < 3; ++c) pool_[4 * i + c] = static_cast<int32_t>(std::lround(channel[c][i % kPoolPixels] * scale));
  }
}

}  // namespace imav::sim
