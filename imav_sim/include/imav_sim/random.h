// Seeded Gaussian noise: one independent stream per sensor, so switching one sensor's noise off
// (or changing its rate) leaves every other stream unchanged.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <random>

namespace imav::sim {

// SplitMix64: spreads (seed, stream) into well-mixed, distinct generator seeds.
inline uint64_t MixSeed(uint64_t seed, uint64_t stream) {
  uint64_t z = seed + 0x9E3779B97F4A7C15ull * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

class Gaussian {
 public:
  Gaussian(uint64_t seed, uint64_t stream) : engine_(MixSeed(seed, stream)) {}
  double operator()(double sigma) { return sigma > 0 ? sigma * normal_(engine_) : 0.0; }
  Eigen::Vector3d Vector(double sigma) {
    const double x = (*this)(sigma), y = (*this)(sigma), z = (*this)(sigma);
    return {x, y, z};
  }

 private:
  std::mt19937_64 engine_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace imav::sim
