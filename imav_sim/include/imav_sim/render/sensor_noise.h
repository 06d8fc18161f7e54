// Seeded Gaussian sensor noise, cheap enough for every channel of every pixel at frame rate.
//
// Random bits: sample s of a frame is the 16-bit word s % 8 (little-endian) of block s / 8 of ARS-5
// (Salmon et al., SC11; passes BigCrush): the 128-bit block number, XORed with a key, through four
// AES rounds and a last one, the round keys a Weyl sequence from the key. The key comes from the
// frame's seed by splitmix64. It is counter-based, so any code path can draw any samples (SIMD with
// AES instructions, others in software) and the same seed gives the same samples everywhere.
//
// Shape: a word's bit 15 is the sign and its other 15 bits one of 32768 equally likely ranks of |Z|,
// mapped by a piecewise-quadratic fit of the half-normal quantile at (rank + 0.5) / 32768: bits 10-14
// pick one of 31 segments (1/32 of the mass each), or, when they are all zero, the tail (the last
// 1/32, |Z| > 2.15 sigma), whose bits 5-9 pick one of 32 finer segments; the remaining bits are the
// position in the segment (each segment's fit weighs its ranks by the normal density, so minimises
// the CDF's error). So there are 65536 equally likely levels, the tails reach 3.97 sigma, the
// kurtosis is 2.998, and the distribution is within 1.6e-4 of the normal CDF everywhere once sigma
// spans 4096 fixed-point steps (Kolmogorov distance; a table of 4096 quantiles is 1.2e-4 away at
// best, and cuts the tails at 3.67 sigma). The magnitudes are scaled so that the variance over all
// levels is sigma^2 to 1e-4 (rescaled and refitted until it is; less below half a grey level, where
// sigma spans few fixed-point steps), and the sign makes the mean exactly zero. The arithmetic is
// 16-bit (one table look-up per coefficient and segment), so that AVX-512 evaluates 32 samples an
// instruction.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace imav::sim {

class SensorNoise {
 public:
  static constexpr int kFracBits = 12;     // samples are grey levels * 2^12 (DistortionMap's fixed point)
  static constexpr double kMaxSigma = 64;  // grey levels

  static constexpr int kSegments = 32;     // of the body (entry 0 unused: the tail) and of the tail

  // ARS-5's round keys for one frame: round key r is key + r * (Weyl constants), r = 0..5.
  struct Key {
    alignas(16) uint8_t round[6][16];
  };
  static Key KeyFor(uint64_t seed);
  // Block `block` of ARS-5 under `key`, in software (the reference every AES-instruction path matches).
  static void Block(const Key& key, uint64_t block, uint8_t out[16]);

  explicit SensorNoise(double sigma);  // sigma in [0, kMaxSigma] grey levels
  double sigma() const { return sigma_; }

  // One random word's sample, grey levels * 2^kFracBits: the magnitude `Magnitude(word)` (16-bit
  // units) with the word's sign, times 2^shift().
  int32_t Sample(uint16_t word) const { return static_cast<int32_t>(signed_[word]) * (1 << shift_); }
  // The signed 16-bit value before the shift, by the quadratic (what the SIMD code evaluates).
  int16_t Signed(uint16_t word) const;
  int shift() const { return shift_; }

  // The coefficient tables the SIMD code looks up: coefficient k (0 constant, 1 linear, 2 quadratic,
  // all unsigned 16-bit) of body segment (word >> 10) & 31 or tail segment (word >> 5) & 31. A
  // segment's magnitude is c0 + mulhi(f, c1 + mulhi(f, c2)), mulhi(a, b) = a * b >> 16, with the
  // fraction f = word << 6 (body) or word << 11 (tail), modulo 2^16.
  const uint16_t* body(int k) const { return body_[k].data(); }
  const uint16_t* tail(int k) const { return tail_[k].data(); }

  // Samples [first, first + count) of the frame with `seed`, in software (the reference).
  void Draw(uint64_t seed, uint64_t first, size_t count, int32_t* out) const { Draw(KeyFor(seed), first, count, out); }
  void Draw(const Key& key, uint64_t first, size_t count, int32_t* out) const;

 private:
  uint16_t Magnitude(uint16_t word) const;
  void Fit(double scale);

  double sigma_;
  int shift_ = 0;
  std::array<std::array<uint16_t, kSegments>, 3> body_{}, tail_{};
  std::vector<int16_t> signed_;  // Signed() of every word
};

}  // namespace imav::sim
