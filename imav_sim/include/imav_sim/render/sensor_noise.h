// Seeded Gaussian sensor noise, fast enough for every channel of every pixel at frame rate.
//
// A splitmix64 stream gives 64 random bits per draw (one pixel); its low three 12-bit slices index
// a table of the normal distribution's quantiles at (i + 0.5) / 4096, scaled so the table's
// variance is exactly sigma^2. So the noise has zero mean (the table is symmetric), exactly the
// requested variance, a Gaussian shape to within its 4096 levels (tails cut at 3.7 sigma), costs a
// table look-up a sample, and the same seed gives the same stream on every machine. Splitmix64 is
// counter-based (draw k mixes seed + k * kIncrement), so SIMD code can draw many pixels at once.
#pragma once

#include <array>
#include <cstdint>

namespace imav::sim {

class SensorNoise {
 public:
  static constexpr int kFracBits = 12;     // samples are grey levels * 2^12 (DistortionMap's fixed point)
  static constexpr double kMaxSigma = 64;  // grey levels; keeps every sample inside int32

  static constexpr int kTableBits = 12;
  static constexpr uint64_t kIncrement = 0x9E3779B97F4A7C15ull;  // splitmix64's counter step

  explicit SensorNoise(double sigma);  // sigma in [0, kMaxSigma] grey levels
  double sigma() const { return sigma_; }
  // The 2^kTableBits samples a slice indexes, grey levels * 2^kFracBits.
  const int32_t* table() const { return table_.data(); }

  // One seeded stream of samples; a small value type, so a loop keeps its state in registers.
  class Stream {
   public:
    // Three independent samples (one pixel's r, g, b) into out[0..2], grey levels * 2^kFracBits;
    // out[3] is left alone. Draw k of Start(seed) is draw 1 of Start(seed + (k - 1) * kIncrement).
    void NextTriple(int32_t out[4]) {
      state_ += kIncrement;
      uint64_t z = state_;
      z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
      z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
      z ^= z >> 31;
      out[0] = table_[z & 4095];
      out[1] = table_[(z >> 12) & 4095];
      out[2] = table_[(z >> 24) & 4095];
    }

    // A stream with no table, for code paths that never draw from it.
    static Stream Silent() { return Stream(0, nullptr); }

   private:
    friend class SensorNoise;
    Stream(uint64_t seed, const int32_t* table) : state_(seed), table_(table) {}
    uint64_t state_;
    const int32_t* table_;
  };
  Stream Start(uint64_t seed) const { return Stream(seed, table_.data()); }

 private:
  double sigma_;
  std::array<int32_t, 1 << kTableBits> table_{};
};

}  // namespace imav::sim
