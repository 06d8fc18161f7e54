#include "imav_sim/render/sensor_noise.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstring>

namespace imav::sim {
namespace {

constexpr uint64_t kWeylLow = 0x9E3779B97F4A7C15ull, kWeylHigh = 0xBB67AE8584CAA73Bull;  // ARS's key schedule

constexpr uint8_t Times2(uint8_t a) { return static_cast<uint8_t>((a << 1) ^ ((a & 0x80) ? 0x1B : 0)); }

constexpr uint8_t GfMultiply(uint8_t a, uint8_t b) {
  uint8_t p = 0;
  for (int i = 0; i < 8; ++i, a = Times2(a), b >>= 1) {
    if (b & 1) p ^= a;
  }
  return p;
}

// The AES S-box: the inverse in GF(2^8) (x^254), then the affine map.
constexpr std::array<uint8_t, 256> MakeSbox() {
  std::array<uint8_t, 256> s{};
  for (int x = 0; x < 256; ++x) {
    uint8_t inverse = 1, power = static_cast<uint8_t>(x);
    for (int e = 254; e > 0; e >>= 1, power = GfMultiply(power, power)) {
      if (e & 1) inverse = GfMultiply(inverse, power);
    }
    uint8_t b = inverse, out = 0x63;
    for (int k = 0; k < 5; ++k) out ^= static_cast<uint8_t>((b << k) | (b >> ((8 - k) & 7)));
    s[x] = out;
  }
  return s;
}
constexpr std::array<uint8_t, 256> kSbox = MakeSbox();

// SubBytes then MixColumns of a row-0 byte, as the little-endian column word it adds (2s, s, s, 3s);
// rows 1-3 add it rotated by 8, 16, 24 bits.
constexpr std::array<uint32_t, 256> MakeMixTable() {
  std::array<uint32_t, 256> t{};
  for (int x = 0; x < 256; ++x) {
    const uint32_t s = kSbox[x], s2 = Times2(kSbox[x]), s3 = s2 ^ s;
    t[x] = s2 | (s << 8) | (s << 16) | (s3 << 24);
  }
  return t;
}
constexpr std::array<uint32_t, 256> kMix = MakeMixTable();

uint32_t Rotl(uint32_t x, int n) { return (x << n) | (x >> (32 - n)); }
uint32_t Byte(uint32_t word, int row) { return (word >> (8 * row)) & 0xff; }

uint32_t LoadWord(const uint8_t* p) {
  return p[0] | (uint32_t{p[1]} << 8) | (uint32_t{p[2]} << 16) | (uint32_t{p[3]} << 24);
}

uint64_t Splitmix64(uint64_t* state) {
  uint64_t z = (*state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// |Z| at rank r of 32768 (the half-normal quantile at (r + 0.5) / 32768), by Newton's method on the
// upper tail probability from the previous rank's root.
const std::vector<double>& HalfNormalQuantiles() {
  static const std::vector<double> q = [] {
    std::vector<double> out(32768);
    double x = 0.0;
    for (size_t r = 0; r < out.size(); ++r) {
      const double tail = (32768.0 - static_cast<double>(r) - 0.5) / 65536.0;  // P(Z > x)
      for (int i = 0; i < 50; ++i) {
        const double step =
            (0.5 * std::erfc(x / std::sqrt(2.0)) - tail) / (std::exp(-0.5 * x * x) / std::sqrt(2.0 * M_PI));
        x += step;
        if (std::abs(step) < 1e-13) break;
      }
      out[r] = x;
    }
    return out;
  }();
  return q;
}

// The ranks, fractions and coefficient slot of one segment.
struct Segment {
  int first_rank, count, frac_shift;
};
Segment BodySegment(int b) { return {(31 - b) * 1024, 1024, 6}; }  // b = 1..31
Segment TailSegment(int t) { return {31744 + 32 * t, 32, 11}; }     // t = 0..31

uint16_t Evaluate(const uint16_t c[3], uint16_t f) {
  uint16_t m = static_cast<uint16_t>((uint32_t{c[2]} * f) >> 16);
  m = static_cast<uint16_t>(m + c[1]);
  m = static_cast<uint16_t>((uint32_t{m} * f) >> 16);
  return static_cast<uint16_t>(m + c[0]);
}

// Least-squares quadratic in f / 2^16 through the segment's quantiles times `scale`, rounded. Each
// rank weighs with the normal density there, so that the fit minimises the CDF's error (density
// times quantile error) rather than the quantile's, which in the last tail segment would let the
// few highest ranks bend the fit away from the rest.
void FitSegment(const Segment& s, double scale, uint16_t c[3]) {
  const std::vector<double>& q = HalfNormalQuantiles();
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (int j = 0; j < s.count; ++j) {
    const double t = static_cast<double>(j << s.frac_shift) / 65536.0;
    const double x = q[s.first_rank + j], weight = std::exp(-0.5 * x * x);  // the density
    const Eigen::Vector3d basis(1.0, t, t * t);
    normal += weight * basis * basis.transpose();
    rhs += weight * basis * (scale * x);
  }
  const Eigen::Vector3d fit = normal.ldlt().solve(rhs);
  c[1] = static_cast<uint16_t>(std::clamp(std::lround(fit[1]), 0L, 40000L));
  c[2] = static_cast<uint16_t>(std::clamp(std::lround(fit[2]), 0L, 20000L));
  c[0] = 0;
  double residual = 0.0;  // the constant that centres the rounded fit's error
  for (int j = 0; j < s.count; ++j) {
    residual += scale * q[s.first_rank + j] - Evaluate(c, static_cast<uint16_t>(j << s.frac_shift));
  }
  c[0] = static_cast<uint16_t>(std::clamp(std::lround(residual / s.count), 0L, 32767L));
}

}  // namespace

SensorNoise::Key SensorNoise::KeyFor(uint64_t seed) {
  uint64_t state = seed;
  const uint64_t low = Splitmix64(&state), high = Splitmix64(&state);
  Key key;
  for (int r = 0; r < 6; ++r) {
    const uint64_t words[2] = {low + r * kWeylLow, high + r * kWeylHigh};
    for (int b = 0; b < 16; ++b) key.round[r][b] = static_cast<uint8_t>(words[b / 8] >> (8 * (b % 8)));
  }
  return key;
}

void SensorNoise::Block(const Key& key, uint64_t block, uint8_t out[16]) {
  uint32_t s[4], k[4];
  for (int c = 0; c < 4; ++c) {
    const uint64_t half = c < 2 ? block : 0;
    const uint32_t counter = static_cast<uint32_t>(half >> (32 * (c % 2)));
    s[c] = counter ^ LoadWord(key.round[0] + 4 * c);
  }
  // aesenc: ShiftRows (column j takes row r from column j + r), SubBytes, MixColumns, round key.
  for (int r = 1; r <= 4; ++r) {
    uint32_t t[4];
    for (int j = 0; j < 4; ++j) {
      k[j] = LoadWord(key.round[r] + 4 * j);
      t[j] = kMix[Byte(s[j], 0)] ^ Rotl(kMix[Byte(s[(j + 1) & 3], 1)], 8) ^
             Rotl(kMix[Byte(s[(j + 2) & 3], 2)], 16) ^ Rotl(kMix[Byte(s[(j + 3) & 3], 3)], 24) ^ k[j];
    }
    std::memcpy(s, t, sizeof(s));
  }
  // aesenclast: no MixColumns.
  for (int j = 0; j < 4; ++j) {
    const uint32_t t = kSbox[Byte(s[j], 0)] | (uint32_t{kSbox[Byte(s[(j + 1) & 3], 1)]} << 8) |
                       (uint32_t{kSbox[Byte(s[(j + 2) & 3], 2)]} << 16) |
                       (uint32_t{kSbox[Byte(s[(j + 3) & 3], 3)]} << 24);
    const uint32_t word = t ^ LoadWord(key.round[5] + 4 * j);
    for (int b = 0; b < 4; ++b) out[4 * j + b] = static_cast<uint8_t>(word >> (8 * b));
  }
}

SensorNoise::SensorNoise(double sigma) : sigma_(sigma), signed_(65536, 0) {
  if (!(sigma > 0)) return;  // no noise: every table zero
  // The largest scale 2^k <= 2^12 per grey level whose magnitudes (up to 4.1 sigma) fit 15 bits.
  int k = 12;
  while (k > 0 && sigma * std::ldexp(1.0, k) > 7800.0) --k;
  shift_ = kFracBits - k;
  const double wanted = sigma * std::ldexp(1.0, k);  // the standard deviation in 16-bit units
  double scale = wanted;
  double best_error = 1e300, best_scale = scale;
  for (int iteration = 0; iteration < 6; ++iteration) {
    Fit(scale);
    double sum2 = 0.0;
    for (int w = 0; w < 32768; ++w) sum2 += static_cast<double>(Magnitude(static_cast<uint16_t>(w))) * Magnitude(static_cast<uint16_t>(w));
    const double sd = std::sqrt(sum2 / 32768.0);
    if (sd <= 0.0) break;  // sigma too small for the fixed point: zero noise
    const double error = std::abs(sd / wanted - 1.0);
    if (error < best_error) best_error = error, best_scale = scale;
    scale *= wanted / sd;
  }
  Fit(best_scale);
  for (int w = 0; w < 65536; ++w) signed_[w] = Signed(static_cast<uint16_t>(w));
}

void SensorNoise::Fit(double scale) {
  for (int b = 1; b < kSegments; ++b) {
    uint16_t c[3];
    FitSegment(BodySegment(b), scale, c);
    for (int k = 0; k < 3; ++k) body_[k][b] = c[k];
  }
  for (int t = 0; t < kSegments; ++t) {
    uint16_t c[3];
    FitSegment(TailSegment(t), scale, c);
    for (int k = 0; k < 3; ++k) tail_[k][t] = c[k];
  }
}

uint16_t SensorNoise::Magnitude(uint16_t word) const {
  const bool in_tail = (word & 0x7C00) == 0;
  const int index = in_tail ? (word >> 5) & 31 : (word >> 10) & 31;
  const auto& table = in_tail ? tail_ : body_;
  const uint16_t c[3] = {table[0][index], table[1][index], table[2][index]};
  return Evaluate(c, static_cast<uint16_t>(word << (in_tail ? 11 : 6)));
}

int16_t SensorNoise::Signed(uint16_t word) const {
  const uint16_t m = Magnitude(word);
  return static_cast<int16_t>((word & 0x8000) ? static_cast<uint16_t>(0u - m) : m);
}

void SensorNoise::Draw(const Key& key, uint64_t first, size_t count, int32_t* out) const {
  uint8_t block[16];
  uint64_t loaded = ~uint64_t{0};
  for (size_t i = 0; i < count; ++i) {
    const uint64_t s = first + i;
    if (s / 8 != loaded) Block(key, loaded = s / 8, block);
    const unsigned w = static_cast<unsigned>(s % 8);
    out[i] = Sample(static_cast<uint16_t>(block[2 * w] | (block[2 * w + 1] << 8)));
  }
}

}  // namespace imav::sim
