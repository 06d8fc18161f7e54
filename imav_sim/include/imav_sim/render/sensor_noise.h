// Seeded Gaussian sensor noise, cheap enough for every channel of every pixel at frame rate.
//
// A fixed pool of kPoolPixels pixels' samples (r, g, b): independent Gaussian draws made once
// (Box-Muller on a splitmix64 stream), the channels made exactly zero-mean, uncorrelated and of
// variance sigma^2. A frame reads the pool in runs of kRunPixels consecutive pixels, each run from
// an offset its seed draws (splitmix64, counter-based). So a sample costs one sequential load (a
// fresh draw per pixel cost two 64-bit multiplies and three table look-ups, a third of the
// render), two pixels share a pool sample with probability 1 / kPoolPixels, as drawing with
// replacement from the pool would, and the same seed gives the same noise on every machine and
// code path. What repeats in every frame are the pool's own sample statistics: two pixels of a run
// correlate as the pool does at their lag, by about 1 / sqrt(kPoolPixels) (0.8 %).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "imav_sim/random.h"

namespace imav::sim {

class SensorNoise {
 public:
  static constexpr int kFracBits = 12;     // samples are grey levels * 2^12 (DistortionMap's fixed point)
  static constexpr double kMaxSigma = 64;  // grey levels; keeps every sample inside int32

  static constexpr int kPoolBits = 14;
  static constexpr size_t kPoolPixels = size_t{1} << kPoolBits;
  static constexpr size_t kRunPixels = 64;

  explicit SensorNoise(double sigma);  // sigma in [0, kMaxSigma] grey levels
  double sigma() const { return sigma_; }

  // The samples of run `run` (pixels run * kRunPixels onwards) of the noise seeded `seed`: pixel k
  // of the run has r, g, b and 0 at [4k, 4k + 3], grey levels * 2^kFracBits.
  const int32_t* Run(uint64_t seed, size_t run) const { return pool_.data() + 4 * Offset(seed, run); }

  // Where run `run` of seed `seed` starts in the pool, in [0, kPoolPixels): the top bits of
  // splitmix64 draw run + 1.
  static size_t Offset(uint64_t seed, size_t run) {
    return static_cast<size_t>(MixSeed(seed, run) >> (64 - kPoolBits));
  }

 private:
  double sigma_;
  std::vector<int32_t> pool_;  // kPoolPixels + kRunPixels - 1 pixels: the last ones repeat the first
};

}  // namespace imav::sim
