#include "imav_sim/render/shutter_remap.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

namespace imav::sim {
namespace {

using Tap = DistortionMapTap;

constexpr int kWeightBits = DistortionMap::kWeightBits;
constexpr int kOne = 1 << kWeightBits;
constexpr int32_t kHalf = 1 << (SensorNoise::kFracBits - 1);
// The sum of a pixel's samples keeps 8 fractional bits before the gain (12 fractional bits), and
// 12 after it, the noise's.
constexpr int kMeanBits = 8;
constexpr int kPreShift = 2 * kWeightBits - kMeanBits;  // 4, plus log2 of the sample count
static_assert(2 * kWeightBits == SensorNoise::kFracBits, "sample and noise fixed points differ");
static_assert(ShutterRemap::kGainBits == 12 && kMeanBits + ShutterRemap::kGainBits - 8 == SensorNoise::kFracBits,
              "the gain's product drops 8 bits");

Eigen::Matrix3d PinholeK(const PinholeView& p) {
  Eigen::Matrix3d k;
  k << p.fx, 0, p.cx, 0, p.fy, p.cy, 0, 0, 1;
  return k;
}

Eigen::Vector2d Transform(const Eigen::Matrix3d& h, const Eigen::Vector2d& p) {
  const Eigen::Vector3d q = h * p.homogeneous();
  return q.head<2>() / std::max(q.z(), 1e-9);
}

// Where a tap may lie: the tap and its right and lower neighbours inside the view, in 1/64 pixel
// (plus a half, for the rounding by truncation).
struct TapLimits {
  float top_u, top_v;
  int width, last_row;
  explicit TapLimits(const PinholeView& p)
      : top_u(static_cast<float>((p.width - 2) * kOne + kOne - 1) + 0.5f),
        top_v(static_cast<float>((p.height - 2) * kOne + kOne - 1) + 0.5f),
        width(p.width),
        last_row(p.height - 1) {}
};

// The tap of pinhole point (x, y) through `h`: float maths (the same on every x86-64 build: no
// fused multiply-adds in the baseline), rounded to 1/64 pixel and clamped into the view.
inline Tap TapAt(float x, float y, const float h[9], const TapLimits& l) {
  const float w = static_cast<float>(kOne) / std::max(h[6] * x + h[7] * y + h[8], 1e-6f);
  const float fu = (h[0] * x + h[1] * y + h[2]) * w + 0.5f;
  const float fv = (h[3] * x + h[4] * y + h[5]) * w + 0.5f;
  const int qu = static_cast<int>(std::min(std::max(fu, 0.0f), l.top_u));
  const int qv = static_cast<int>(std::min(std::max(fv, 0.0f), l.top_v));
  const int iu = qu >> kWeightBits, wu = qu & (kOne - 1);
  const int iv = qv >> kWeightBits, wv = qv & (kOne - 1);
  Tap t;
  t.offset = static_cast<uint32_t>((static_cast<size_t>(l.last_row - iv) * l.width + iu) * 4);
  t.vertical[0] = static_cast<uint8_t>(kOne - wv);
  t.vertical[1] = static_cast<uint8_t>(wv);
  t.horizontal[0] = static_cast<uint8_t>(kOne - wu);
  t.horizontal[1] = static_cast<uint8_t>(wu);
  return t;
}

// The frame's arrays, for the kernels.
struct Job {
  const uint8_t* view;
  ptrdiff_t row_below;
  const float* su;
  const float* sv;
  const float* rows;  // n x height homographies of 9 floats, sample-major
  int n, shift, width, height;
  TapLimits limits;
  const uint16_t* gains;
  const SensorNoise* noise;
  uint64_t seed;
  uint8_t* rgb;
};

// Output pixels [begin, end) of row v: the mean of the n = 2^(shift - kPreShift) samples (each
// blended vertically, then horizontally, as DistortionMap's), times the gain, plus the noise,
// rounded and clamped. The reference the AVX2 path matches.
template <bool kNoise>
void EffectsScalar(const Job& j, int v, int begin, int end) {
  constexpr int32_t kSilent[4] = {0, 0, 0, 0};
  const size_t row = static_cast<size_t>(v) * j.width;
  for (int u = begin; u < end; ++u) {
    const size_t i = row + u;
    int32_t sum[3] = {0, 0, 0};
    for (int k = 0; k < j.n; ++k) {
      const Tap t = TapAt(j.su[i], j.sv[i], j.rows + 9 * (static_cast<size_t>(k) * j.height + v), j.limits);
      const uint8_t* a = j.view + t.offset;
      const uint8_t* b = a + j.row_below;
      for (int c = 0; c < 3; ++c) {
        const int32_t left = a[c] * t.vertical[0] + b[c] * t.vertical[1];
        const int32_t right = a[4 + c] * t.vertical[0] + b[4 + c] * t.vertical[1];
        sum[c] += left * t.horizontal[0] + right * t.horizontal[1];
      }
    }
    const int32_t* z = kNoise ? j.noise->Run(j.seed, i / SensorNoise::kRunPixels) + 4 * (i % SensorNoise::kRunPixels)
                              : kSilent;
    const int32_t g = j.gains[i];
    for (int c = 0; c < 3; ++c) {
      const int32_t light = ((sum[c] >> j.shift) * g + 128) >> 8;
      const int32_t value = (light + z[c] + kHalf) >> SensorNoise::kFracBits;
      j.rgb[3 * i + c] = static_cast<uint8_t>(std::clamp(value, 0, 255));
    }
  }
}

#if defined(__x86_64__) && defined(__GNUC__)
#define IMAV_AVX2 __attribute__((target("avx2"), always_inline)) inline

// TapAt for eight points, into `out`: the same float operations in the same order (each IEEE
// rounded alike, so the same taps to the bit), the taps' bytes assembled as 32-bit words.
IMAV_AVX2 void TapsAvx2(__m256 x, __m256 y, const float h[9], const TapLimits& l, Tap* out) {
  const __m256 z = _mm256_max_ps(
      _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(_mm256_set1_ps(h[6]), x), _mm256_mul_ps(_mm256_set1_ps(h[7]), y)),
                    _mm256_set1_ps(h[8])),
      _mm256_set1_ps(1e-6f));
  const __m256 nu = _mm256_add_ps(
      _mm256_add_ps(_mm256_mul_ps(_mm256_set1_ps(h[0]), x), _mm256_mul_ps(_mm256_set1_ps(h[1]), y)), _mm256_set1_ps(h[2]));
  const __m256 nv = _mm256_add_ps(
      _mm256_add_ps(_mm256_mul_ps(_mm256_set1_ps(h[3]), x), _mm256_mul_ps(_mm256_set1_ps(h[4]), y)), _mm256_set1_ps(h[5]));
  const __m256 half = _mm256_set1_ps(0.5f), zero = _mm256_setzero_ps();
  const __m256 w = _mm256_div_ps(_mm256_set1_ps(static_cast<float>(kOne)), z);
  const __m256 fu = _mm256_add_ps(_mm256_mul_ps(nu, w), half);
  const __m256 fv = _mm256_add_ps(_mm256_mul_ps(nv, w), half);
  // std::min(std::max(f, 0), top): max_ps and min_ps agree with them but on NaNs (none arise:
  // z >= 1e-6 and the homography is finite) and on the sign of a zero, which truncates alike.
  const __m256i qu = _mm256_cvttps_epi32(_mm256_min_ps(_mm256_max_ps(fu, zero), _mm256_set1_ps(l.top_u)));
  const __m256i qv = _mm256_cvttps_epi32(_mm256_min_ps(_mm256_max_ps(fv, zero), _mm256_set1_ps(l.top_v)));
  const __m256i mask = _mm256_set1_epi32(kOne - 1), one = _mm256_set1_epi32(kOne);
  const __m256i iu = _mm256_srai_epi32(qu, kWeightBits), wu = _mm256_and_si256(qu, mask);
  const __m256i iv = _mm256_srai_epi32(qv, kWeightBits), wv = _mm256_and_si256(qv, mask);
  const __m256i offset = _mm256_slli_epi32(
      _mm256_add_epi32(_mm256_mullo_epi32(_mm256_sub_epi32(_mm256_set1_epi32(l.last_row), iv), _mm256_set1_epi32(l.width)), iu),
      2);
  const __m256i weights =
      _mm256_or_si256(_mm256_or_si256(_mm256_sub_epi32(one, wv), _mm256_slli_epi32(wv, 8)),
                      _mm256_or_si256(_mm256_slli_epi32(_mm256_sub_epi32(one, wu), 16), _mm256_slli_epi32(wu, 24)));
  const __m256i lo = _mm256_unpacklo_epi32(offset, weights), hi = _mm256_unpackhi_epi32(offset, weights);
  _mm256_store_si256(reinterpret_cast<__m256i*>(out), _mm256_permute2x128_si256(lo, hi, 0x20));
  _mm256_store_si256(reinterpret_cast<__m256i*>(out + 4), _mm256_permute2x128_si256(lo, hi, 0x31));
}

// One pixel per 128-bit half (p in the low, q in the high): r, g, b, alpha sums of its bilinear
// sample, as DistortionMap's AVX2 path makes them.
IMAV_AVX2 __m256i Sample2(const uint8_t* view, ptrdiff_t row_below, uint32_t p, uint32_t q, __m256i vertical,
                          __m256i horizontal) {
  const __m256i by_channel = _mm256_setr_epi8(0, 1, 8, 9, 2, 3, 10, 11, 4, 5, 12, 13, 6, 7, 14, 15,  //
                                              0, 1, 8, 9, 2, 3, 10, 11, 4, 5, 12, 13, 6, 7, 14, 15);
  auto load = [](const uint8_t* a) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(a)); };
  const uint8_t* pu = view + p;
  const uint8_t* qu = view + q;
  const __m256i upper = _mm256_inserti128_si256(_mm256_castsi128_si256(load(pu)), load(qu), 1);
  const __m256i lower = _mm256_inserti128_si256(_mm256_castsi128_si256(load(pu + row_below)), load(qu + row_below), 1);
  const __m256i rows = _mm256_maddubs_epi16(_mm256_unpacklo_epi8(upper, lower), vertical);
  return _mm256_madd_epi16(_mm256_shuffle_epi8(rows, by_channel), horizontal);
}

IMAV_AVX2 __m256i Noise2(const int32_t* run, int k) {
  return _mm256_inserti128_si256(
      _mm256_castsi128_si256(_mm_loadu_si128(reinterpret_cast<const __m128i*>(run + 4 * k))),
      _mm_loadu_si128(reinterpret_cast<const __m128i*>(run + 4 * (k + 4))), 1);
}

// The mean of a register's sums (shifted right by `shift`) times the gains of its two pixels
// (`which` picks them from the eight in `gains`), to 12 fractional bits.
IMAV_AVX2 __m256i Light(__m256i sum, __m128i shift, __m256i gains, __m256i which) {
  const __m256i mean = _mm256_sra_epi32(sum, shift);
  return _mm256_srai_epi32(
      _mm256_add_epi32(_mm256_mullo_epi32(mean, _mm256_permutevar8x32_epi32(gains, which)), _mm256_set1_epi32(128)), 8);
}

// Row v eight pixels at a time, in registers a = (u, u+4), b = (u+1, u+5), c = (u+2, u+6),
// d = (u+3, u+7) as DistortionMap's AVX2 path: per sample the eight taps computed (TapsAvx2) and
// their samples summed, then the same arithmetic as EffectsScalar. Needs width % 8 == 0 (groups
// never straddle a noise run); the last group of the last row, whose 32-byte store would pass the
// image's end, is the scalar path's.
template <bool kNoise>
__attribute__((target("avx2"))) void EffectsAvx2(const Job& j, int v) {
  static_assert(SensorNoise::kRunPixels % 8 == 0, "an iteration's pixels share a run");
  static_assert(sizeof(Tap) == 8, "the weight shuffles assume 8-byte taps");
  const __m256i half = _mm256_set1_epi32(kHalf);
  const __m128i shift = _mm_cvtsi32_si128(j.shift);
  const __m256i drop_alpha = _mm256_setr_epi8(0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, -1, -1, -1, -1,  //
                                              0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, -1, -1, -1, -1);
  const __m256i join_halves = _mm256_setr_epi32(0, 1, 2, 4, 5, 6, 3, 7);
  const __m256i vertical0 = _mm256_set1_epi16(0x0504), vertical1 = _mm256_set1_epi16(0x0d0c);
  const __m256i horizontal0 = _mm256_set1_epi32(static_cast<int32_t>(0x80078006u));
  const __m256i horizontal1 = _mm256_set1_epi32(static_cast<int32_t>(0x800f800eu));
  const __m256i gain_a = _mm256_setr_epi32(0, 0, 0, 0, 4, 4, 4, 4), gain_b = _mm256_setr_epi32(1, 1, 1, 1, 5, 5, 5, 5);
  const __m256i gain_c = _mm256_setr_epi32(2, 2, 2, 2, 6, 6, 6, 6), gain_d = _mm256_setr_epi32(3, 3, 3, 3, 7, 7, 7, 7);
  const size_t row = static_cast<size_t>(v) * j.width;
  const int end = v == j.height - 1 ? j.width - 8 : j.width;
  alignas(32) Tap t[8];
  int u = 0;
  for (; u + 8 <= end; u += 8) {
    const size_t i = row + u;
    const __m256 x = _mm256_loadu_ps(j.su + i), y = _mm256_loadu_ps(j.sv + i);
    __m256i a = _mm256_setzero_si256(), b = a, c = a, d = a;
    for (int k = 0; k < j.n; ++k) {
      TapsAvx2(x, y, j.rows + 9 * (static_cast<size_t>(k) * j.height + v), j.limits, t);
      const __m256i taps04 = _mm256_inserti128_si256(
          _mm256_castsi128_si256(_mm_load_si128(reinterpret_cast<const __m128i*>(t))),
          _mm_load_si128(reinterpret_cast<const __m128i*>(t + 4)), 1);
      const __m256i taps26 = _mm256_inserti128_si256(
          _mm256_castsi128_si256(_mm_load_si128(reinterpret_cast<const __m128i*>(t + 2))),
          _mm_load_si128(reinterpret_cast<const __m128i*>(t + 6)), 1);
      a = _mm256_add_epi32(a, Sample2(j.view, j.row_below, t[0].offset, t[4].offset, _mm256_shuffle_epi8(taps04, vertical0),
                                      _mm256_shuffle_epi8(taps04, horizontal0)));
      b = _mm256_add_epi32(b, Sample2(j.view, j.row_below, t[1].offset, t[5].offset, _mm256_shuffle_epi8(taps04, vertical1),
                                      _mm256_shuffle_epi8(taps04, horizontal1)));
      c = _mm256_add_epi32(c, Sample2(j.view, j.row_below, t[2].offset, t[6].offset, _mm256_shuffle_epi8(taps26, vertical0),
                                      _mm256_shuffle_epi8(taps26, horizontal0)));
      d = _mm256_add_epi32(d, Sample2(j.view, j.row_below, t[3].offset, t[7].offset, _mm256_shuffle_epi8(taps26, vertical1),
                                      _mm256_shuffle_epi8(taps26, horizontal1)));
    }
    const __m256i g = _mm256_cvtepu16_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(j.gains + i)));
    a = Light(a, shift, g, gain_a), b = Light(b, shift, g, gain_b);
    c = Light(c, shift, g, gain_c), d = Light(d, shift, g, gain_d);
    if (kNoise) {
      const int32_t* z = j.noise->Run(j.seed, i / SensorNoise::kRunPixels) + 4 * (i % SensorNoise::kRunPixels);
      a = _mm256_add_epi32(a, Noise2(z, 0)), b = _mm256_add_epi32(b, Noise2(z, 1));
      c = _mm256_add_epi32(c, Noise2(z, 2)), d = _mm256_add_epi32(d, Noise2(z, 3));
    }
    a = _mm256_srai_epi32(_mm256_add_epi32(a, half), SensorNoise::kFracBits);
    b = _mm256_srai_epi32(_mm256_add_epi32(b, half), SensorNoise::kFracBits);
    c = _mm256_srai_epi32(_mm256_add_epi32(c, half), SensorNoise::kFracBits);
    d = _mm256_srai_epi32(_mm256_add_epi32(d, half), SensorNoise::kFracBits);
    const __m256i bytes = _mm256_packus_epi16(_mm256_packs_epi32(a, b), _mm256_packs_epi32(c, d));
    const __m256i packed = _mm256_permutevar8x32_epi32(_mm256_shuffle_epi8(bytes, drop_alpha), join_halves);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(j.rgb + 3 * i), packed);
  }
  EffectsScalar<kNoise>(j, v, u, j.width);
}
#undef IMAV_AVX2
#endif

}  // namespace

Eigen::Matrix3d MotionHomography(const Eigen::Isometry3d& drawn, const Eigen::Isometry3d& at,
                                 const std::optional<ScenePlane>& plane) {
  // A point X_t of the camera at `at` is X = R X_t + t in the drawn camera's frame; on the plane
  // n_t . X_t = d_t, so X = (R + t n_t^T / d_t) X_t.
  const Eigen::Isometry3d relative = drawn.inverse(Eigen::Isometry) * at;
  Eigen::Matrix3d m = relative.linear();
  if (plane) {
    const Eigen::Vector3d n = at.linear().transpose() * plane->normal;
    const double d = plane->offset - plane->normal.dot(at.translation());
    if (std::abs(d) > 1e-6) m += relative.translation() * n.transpose() / d;
  }
  return m;
}

Eigen::Matrix3d MotionHomography(const PinholeView& view, const Eigen::Isometry3d& drawn, const Eigen::Isometry3d& at,
                                 const std::optional<ScenePlane>& plane) {
  const Eigen::Matrix3d k = PinholeK(view);
  return k * MotionHomography(drawn, at, plane) * k.inverse();
}

int ShutterRemap::Plan(const ShutterFrame& f) {
  const int w = map_->width(), h = map_->height();
  const PinholeView& p = map_->pinhole();
  const bool moving = f.motion && !f.motion->poses.empty();
  const double t_ref = moving ? f.motion->reference_time : 0.0;
  const Eigen::Matrix3d k = PinholeK(p), k_inverse = k.inverse();
  auto row_time = [&](double v) { return t_ref + RollingShutterRowOffset(v, h, f.readout); };
  auto homography = [&](double t) -> Eigen::Matrix3d {
    if (!moving) return Eigen::Matrix3d::Identity();
    return k * MotionHomography(f.drawn, f.motion->At(t), f.plane) * k_inverse;
  };
  // The blur's longest path over the exposure, on a grid of source points.
  int n = 1;
  if (moving && f.exposure > 0) {
    double longest = 0.0;
    for (int gv = 0; gv < 5; ++gv) {
      const int v = gv * (h - 1) / 4;
      const Eigen::Matrix3d early = homography(row_time(v) - f.exposure / 2), late = homography(row_time(v) + f.exposure / 2);
      for (int gu = 0; gu < 9; ++gu) {
        const int u = gu * (w - 1) / 8;
        const size_t i = static_cast<size_t>(v) * w + u;
        const Eigen::Vector2d s(map_->SourceU()[i], map_->SourceV()[i]);
        longest = std::max(longest, (Transform(late, s) - Transform(early, s)).norm());
      }
    }
    while (n < std::clamp(f.max_taps, 1, 8) && longest / n > 1.0) n *= 2;
  }
  taps_ = n;
  homographies_.resize(static_cast<size_t>(n) * h);
  rows_.resize(homographies_.size() * 9);
  for (int s = 0; s < n; ++s) {
    const double within = f.exposure > 0 && n > 1 ? ((s + 0.5) / n - 0.5) * f.exposure : 0.0;
    for (int v = 0; v < h; ++v) {
      const size_t index = static_cast<size_t>(s) * h + v;
      Eigen::Matrix3d& m = homographies_[index];
      m = homography(row_time(v) + within);
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) rows_[9 * index + 3 * r + c] = static_cast<float>(m(r, c));
    }
  }
  return n;
}

Eigen::Vector2d ShutterRemap::Sample(int k, int u, int v) const {
  const PinholeView& p = map_->pinhole();
  const size_t i = static_cast<size_t>(v) * map_->width() + u;
  const Tap t = TapAt(map_->SourceU()[i], map_->SourceV()[i], rows_.data() + 9 * (static_cast<size_t>(k) * map_->height() + v),
                      TapLimits(p));
  const size_t texel = t.offset / 4;
  const int iu = static_cast<int>(texel % p.width);
  const int iv = p.height - 1 - static_cast<int>(texel / p.width);
  return {iu + t.horizontal[1] / double(kOne), iv + t.vertical[1] / double(kOne)};
}

void ShutterRemap::Apply(const uint8_t* pinhole_rgba, const uint16_t* gains, const SensorNoise* noise,
                         uint64_t noise_seed, uint8_t* rgb, RemapPath path) const {
  if (taps_ < 1) return;
  int shift = kPreShift;
  for (int m = taps_; m > 1; m /= 2) ++shift;
  const PinholeView& p = map_->pinhole();
  const Job j{pinhole_rgba, -static_cast<ptrdiff_t>(p.width) * 4, map_->SourceU().data(), map_->SourceV().data(),
              rows_.data(), taps_, shift, map_->width(), map_->height(), TapLimits(p), gains, noise, noise_seed, rgb};
#if defined(__x86_64__) && defined(__GNUC__)
  if (path == RemapPath::kAvx2 && DistortionMap::Supported(RemapPath::kAvx2) && j.width % 8 == 0 && j.width >= 16) {
    for (int v = 0; v < j.height; ++v) noise ? EffectsAvx2<true>(j, v) : EffectsAvx2<false>(j, v);
    return;
  }
#endif
  (void)path;
  for (int v = 0; v < j.height; ++v) noise ? EffectsScalar<true>(j, v, 0, j.width) : EffectsScalar<false>(j, v, 0, j.width);
}

std::vector<float> VignettingProfile(const CameraModel& camera, double vignetting) {
  std::vector<float> out;
  if (!(vignetting > 0)) return out;
  const double cx = camera.K(0, 2), cy = camera.K(1, 2);
  double r2_max = 0.0;
  for (const double u : {-0.5, camera.width - 0.5}) {
    for (const double v : {-0.5, camera.height - 0.5}) r2_max = std::max(r2_max, (u - cx) * (u - cx) + (v - cy) * (v - cy));
  }
  out.resize(static_cast<size_t>(camera.width) * camera.height);
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      const double r2 = (u - cx) * (u - cx) + (v - cy) * (v - cy);
      out[static_cast<size_t>(v) * camera.width + u] = static_cast<float>(1.0 - vignetting * r2 / r2_max);
    }
  }
  return out;
}

void MakeGains(const std::vector<float>& vignette, double gain, size_t pixels, std::vector<uint16_t>* gains) {
  gains->resize(pixels);
  const float scale = static_cast<float>(gain * (1 << ShutterRemap::kGainBits));
  const float top = static_cast<float>(ShutterRemap::kMaxGain);
  if (vignette.empty()) {
    const uint16_t g = static_cast<uint16_t>(std::min(std::max(scale + 0.5f, 0.0f), top));
    std::fill(gains->begin(), gains->end(), g);
    return;
  }
  for (size_t i = 0; i < pixels; ++i) {
    (*gains)[i] = static_cast<uint16_t>(std::min(std::max(vignette[i] * scale + 0.5f, 0.0f), top));
  }
}

}  // namespace imav::sim
