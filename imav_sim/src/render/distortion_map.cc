#include "imav_sim/render/distortion_map.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

namespace imav::sim {

Eigen::Matrix4d OpticalToClip(const PinholeView& view, double near) {
  // Window x = u + 0.5 = fx x/z + cx + 0.5 and NDC x = 2 (window x) / W - 1; window y from the
  // bottom = H - 0.5 - v; w_clip = z; depth_clip = near so depth = near / z.
  const double w = view.width, h = view.height;
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 0) = 2.0 * view.fx / w;
  m(0, 2) = 2.0 * (view.cx + 0.5) / w - 1.0;
  m(1, 1) = -2.0 * view.fy / h;
  m(1, 2) = 1.0 - 2.0 * (view.cy + 0.5) / h;
  m(2, 3) = near;
  m(3, 2) = 1.0;
  return m;
}

bool DistortionMap::Build(const CameraModel& camera, double scale, DistortionMap* map, std::string* error,
                          int margin) {
#ifdef __SSSE3__
  if (!__builtin_cpu_supports("ssse3")) {
    *error = "this build's distortion remap needs a CPU with SSSE3 (built with -mssse3)";
    return false;
  }
#endif
  if (camera.width <= 0 || camera.height <= 0 || camera.width > 8192 || camera.height > 8192) {
    *error = "camera size " + std::to_string(camera.width) + "x" + std::to_string(camera.height) +
             " is outside 1..8192 pixels";
    return false;
  }
  if (!camera.K.allFinite() || !(camera.K(0, 0) > 0) || !(camera.K(1, 1) > 0)) {
    *error = "camera matrix K must be finite with positive focal lengths";
    return false;
  }
  if (!(scale > 0) || scale > 8) {
    *error = "pinhole scale must be in (0, 8]";
    return false;
  }
  if (margin < 0 || margin > 256) {
    *error = "pinhole margin must be in [0, 256] pixels";
    return false;
  }
  const int w = camera.width, h = camera.height;
  std::vector<Eigen::Vector2d> source(static_cast<size_t>(w) * h);
  Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      Eigen::Vector2d n;
      if (!camera.Undistort(camera.PixelToNormalised({u, v}), &n)) {
        *error = "the lens distortion does not invert at pixel (" + std::to_string(u) + ", " + std::to_string(v) +
                 "): the distortion coefficients fold the image";
        return false;
      }
      source[static_cast<size_t>(v) * w + u] = n;
      lo = lo.cwiseMin(n);
      hi = hi.cwiseMax(n);
    }
  }
  // A folding distortion can still invert pixel by pixel, onto the wrong branch: the sources
  // must advance with the pixels along every row and column.
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const Eigen::Vector2d& n = source[static_cast<size_t>(v) * w + u];
      if ((u > 0 && !(n.x() > source[static_cast<size_t>(v) * w + u - 1].x())) ||
          (v > 0 && !(n.y() > source[static_cast<size_t>(v - 1) * w + u].y()))) {
        *error = "the lens distortion folds the image at pixel (" + std::to_string(u) + ", " + std::to_string(v) + ")";
        return false;
      }
    }
  }
  PinholeView p;
  p.fx = scale * camera.K(0, 0);
  p.fy = scale * camera.K(1, 1);
  // Source points land in [1, size - 2]: every bilinear tap and its right/lower neighbour exist.
  p.cx = 1.0 + margin - std::floor(p.fx * lo.x());
  p.cy = 1.0 + margin - std::floor(p.fy * lo.y());
  p.width = static_cast<int>(std::ceil(p.fx * hi.x() + p.cx)) + 2 + margin;
  p.height = static_cast<int>(std::ceil(p.fy * hi.y() + p.cy)) + 2 + margin;
  if (p.width > 16384 || p.height > 16384) {
    *error = "the undistorted view needs " + std::to_string(p.width) + "x" + std::to_string(p.height) +
             " pixels: the distortion is too strong to render";
    return false;
  }

  DistortionMap m;
  m.width_ = w;
  m.height_ = h;
  m.pinhole_ = p;
  m.taps_.resize(source.size());
  m.source_u_.resize(source.size());
  m.source_v_.resize(source.size());
  const int one = 1 << kWeightBits;
  for (size_t i = 0; i < source.size(); ++i) {
    const double su = p.fx * source[i].x() + p.cx, sv = p.fy * source[i].y() + p.cy;
    m.source_u_[i] = static_cast<float>(su);
    m.source_v_[i] = static_cast<float>(sv);
    int iu = static_cast<int>(std::floor(su)), iv = static_cast<int>(std::floor(sv));
    int wx = static_cast<int>(std::lround((su - iu) * one)), wy = static_cast<int>(std::lround((sv - iv) * one));
    if (wx == one) wx = 0, ++iu;  // rounding reached the next texel
    if (wy == one) wy = 0, ++iv;
    const int gl_row = p.height - 1 - iv;
    m.taps_[i] = {static_cast<uint32_t>((static_cast<size_t>(gl_row) * p.width + iu) * 4),
                  {static_cast<uint8_t>(one - wy), static_cast<uint8_t>(wy)},
                  {static_cast<uint8_t>(one - wx), static_cast<uint8_t>(wx)}};
  }
  *map = std::move(m);
  return true;
}

Eigen::Vector2d DistortionMap::Source(int u, int v) const {
  const Tap& t = taps_[static_cast<size_t>(v) * width_ + u];
  const size_t texel = t.offset / 4;
  const int iu = static_cast<int>(texel % pinhole_.width);
  const int iv = pinhole_.height - 1 - static_cast<int>(texel / pinhole_.width);
  return {iu + t.horizontal[1] / double(1 << kWeightBits), iv + t.vertical[1] / double(1 << kWeightBits)};
}

namespace {

static_assert(2 * DistortionMap::kWeightBits == SensorNoise::kFracBits, "sample and noise fixed points differ");
constexpr int32_t kHalf = 1 << (SensorNoise::kFracBits - 1);

// Output pixels [begin, end): the two texels of the source row pair blended vertically, then
// horizontally, plus the noise, rounded and clamped. The reference every other path matches.
template <bool kNoise>
void RemapScalar(const uint8_t* pinhole_rgba, ptrdiff_t row_below, const DistortionMapTap* taps, size_t begin,
                 size_t end, const SensorNoise* noise, uint64_t seed, uint8_t* rgb) {
  constexpr int32_t kSilent[4] = {0, 0, 0, 0};
  const int32_t* run = kSilent;
  for (size_t i = begin; i < end; ++i) {
    const DistortionMapTap t = taps[i];
    const uint8_t* a = pinhole_rgba + t.offset;
    const uint8_t* b = a + row_below;
    if (kNoise && (i == begin || i % SensorNoise::kRunPixels == 0)) run = noise->Run(seed, i / SensorNoise::kRunPixels);
    const int32_t* n = kNoise ? run + 4 * (i % SensorNoise::kRunPixels) : kSilent;
    for (int c = 0; c < 3; ++c) {
      const int32_t left = a[c] * t.vertical[0] + b[c] * t.vertical[1];
      const int32_t right = a[4 + c] * t.vertical[0] + b[4 + c] * t.vertical[1];
      const int32_t value =
          (left * t.horizontal[0] + right * t.horizontal[1] + n[c] + kHalf) >> SensorNoise::kFracBits;
      rgb[3 * i + c] = static_cast<uint8_t>(std::clamp(value, 0, 255));
    }
  }
}

#ifdef __SSSE3__
// The same arithmetic two pixels at a time: each pixel's upper and lower texel pairs interleaved
// byte by byte for pmaddubsw (vertical), regrouped per channel for pmaddwd (horizontal), packed
// with saturation (the clamp).
template <bool kNoise>
void RemapSsse3(const uint8_t* pinhole_rgba, ptrdiff_t row_below, const DistortionMapTap* taps, size_t count,
                const SensorNoise* noise, uint64_t seed, uint8_t* rgb) {
  const __m128i half = _mm_set1_epi32(kHalf);
  const __m128i by_channel = _mm_setr_epi8(0, 1, 8, 9, 2, 3, 10, 11, 4, 5, 12, 13, 6, 7, 14, 15);
  const __m128i drop_alpha = _mm_setr_epi8(0, 1, 2, 4, 5, 6, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1);
  auto load_pairs = [](const uint8_t* p, const uint8_t* q) {  // 8 bytes from each
    return _mm_castpd_si128(_mm_loadh_pd(_mm_castsi128_pd(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p))),
                                         reinterpret_cast<const double*>(q)));
  };
  auto horizontal = [&](__m128i vertical, const DistortionMapTap& t) {
    int16_t h[2];
    for (int k = 0; k < 2; ++k) h[k] = t.horizontal[k];
    int32_t weights;
    std::memcpy(&weights, h, 4);
    return _mm_madd_epi16(_mm_shuffle_epi8(vertical, by_channel), _mm_set1_epi32(weights));
  };
  const int32_t* run = nullptr;
  size_t i = 0;
  // Stores write 8 bytes for 6: stop one pair early so the last ones stay inside the image.
  for (; i + 3 < count; i += 2) {
    const DistortionMapTap ti = taps[i], tj = taps[i + 1];
    const uint8_t* ai = pinhole_rgba + ti.offset;
    const uint8_t* aj = pinhole_rgba + tj.offset;
    const __m128i upper = load_pairs(ai, aj), lower = load_pairs(ai + row_below, aj + row_below);
    int16_t vi, vj;
    std::memcpy(&vi, ti.vertical, 2);
    std::memcpy(&vj, tj.vertical, 2);
    __m128i si = horizontal(_mm_maddubs_epi16(_mm_unpacklo_epi8(upper, lower), _mm_set1_epi16(vi)), ti);
    __m128i sj = horizontal(_mm_maddubs_epi16(_mm_unpackhi_epi8(upper, lower), _mm_set1_epi16(vj)), tj);
    if (kNoise) {  // a pair never straddles two runs
      if (i % SensorNoise::kRunPixels == 0) run = noise->Run(seed, i / SensorNoise::kRunPixels);
      const int32_t* n = run + 4 * (i % SensorNoise::kRunPixels);
      si = _mm_add_epi32(si, _mm_loadu_si128(reinterpret_cast<const __m128i*>(n)));
      sj = _mm_add_epi32(sj, _mm_loadu_si128(reinterpret_cast<const __m128i*>(n + 4)));
    }
    si = _mm_srai_epi32(_mm_add_epi32(si, half), SensorNoise::kFracBits);
    sj = _mm_srai_epi32(_mm_add_epi32(sj, half), SensorNoise::kFracBits);
    const __m128i bytes = _mm_shuffle_epi8(_mm_packus_epi16(_mm_packs_epi32(si, sj), si), drop_alpha);
    _mm_storel_epi64(reinterpret_cast<__m128i*>(rgb + 3 * i), bytes);
  }
  RemapScalar<kNoise>(pinhole_rgba, row_below, taps, i, count, noise, seed, rgb);
}
#endif

#if defined(__x86_64__) && defined(__GNUC__)
#define IMAV_AVX2 __attribute__((target("avx2"), always_inline)) inline

// One pixel per 128-bit half: the two texels (8 bytes, of the 16 loaded) of the upper and the lower
// row at p and q interleaved for pmaddubsw (vertical), regrouped per channel for pmaddwd
// (horizontal): r, g, b, alpha sums.
IMAV_AVX2 __m256i SamplePair(const uint8_t* pinhole_rgba, ptrdiff_t row_below, uint32_t p, uint32_t q,
                             __m256i vertical, __m256i horizontal) {
  const __m256i by_channel = _mm256_setr_epi8(0, 1, 8, 9, 2, 3, 10, 11, 4, 5, 12, 13, 6, 7, 14, 15,  //
                                              0, 1, 8, 9, 2, 3, 10, 11, 4, 5, 12, 13, 6, 7, 14, 15);
  auto load = [](const uint8_t* a) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(a)); };
  const uint8_t* pu = pinhole_rgba + p;
  const uint8_t* qu = pinhole_rgba + q;
  const __m256i upper = _mm256_inserti128_si256(_mm256_castsi128_si256(load(pu)), load(qu), 1);
  const __m256i lower =
      _mm256_inserti128_si256(_mm256_castsi128_si256(load(pu + row_below)), load(qu + row_below), 1);
  const __m256i rows = _mm256_maddubs_epi16(_mm256_unpacklo_epi8(upper, lower), vertical);
  return _mm256_madd_epi16(_mm256_shuffle_epi8(rows, by_channel), horizontal);
}

// The noise samples of pixels k and k + 4 (4 int32 each, from `run`), a half-register each.
IMAV_AVX2 __m256i NoisePair(const int32_t* run, int k) {
  return _mm256_inserti128_si256(
      _mm256_castsi128_si256(_mm_loadu_si128(reinterpret_cast<const __m128i*>(run + 4 * k))),
      _mm_loadu_si128(reinterpret_cast<const __m128i*>(run + 4 * (k + 4))), 1);
}

// How many pixels ahead the remap prefetches its taps and their texel rows: the hardware
// prefetchers alone leave it waiting on them (about 15 % of its time on the development machine).
constexpr size_t kPrefetch = 256;

// Eight pixels an iteration, one per 128-bit half of four registers: a = (i, i+4), b = (i+1, i+5),
// c = (i+2, i+6), d = (i+3, i+7), so that two packs put pixels i..i+3 in the low half and i+4..i+7
// in the high one. Per pixel: its upper and lower 16 texel bytes interleaved for pmaddubsw
// (vertical), regrouped per channel for pmaddwd (horizontal), the weights shuffled out of the
// taps; the noise of each half loaded from its run.
template <bool kNoise>
__attribute__((target("avx2"))) void RemapAvx2(const uint8_t* pinhole_rgba, ptrdiff_t row_below,
                                               const DistortionMapTap* taps, size_t count, const SensorNoise* noise,
                                               uint64_t seed, uint8_t* rgb) {
  static_assert(SensorNoise::kRunPixels % 8 == 0, "an iteration's pixels share a run");
  static_assert(sizeof(DistortionMapTap) == 8, "the weight shuffles assume 8-byte taps");
  const __m256i half = _mm256_set1_epi32(kHalf);
  const __m256i drop_alpha = _mm256_setr_epi8(0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, -1, -1, -1, -1,  //
                                              0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, -1, -1, -1, -1);
  const __m256i join_halves = _mm256_setr_epi32(0, 1, 2, 4, 5, 6, 3, 7);
  // The vertical byte pair and the zero-extended horizontal weights of the first (0) or the
  // second (1) tap in each half.
  const __m256i vertical0 = _mm256_set1_epi16(0x0504), vertical1 = _mm256_set1_epi16(0x0d0c);
  const __m256i horizontal0 = _mm256_set1_epi32(static_cast<int32_t>(0x80078006u));
  const __m256i horizontal1 = _mm256_set1_epi32(static_cast<int32_t>(0x800f800eu));
  const int32_t* run = nullptr;
  size_t i = 0;
  // Stores write 32 bytes for 24: stop while three more pixels remain so they stay in the image.
  for (; i + 11 <= count; i += 8) {
    const DistortionMapTap* t = taps + i;
    if (i + kPrefetch < count) {
      _mm_prefetch(reinterpret_cast<const char*>(t + kPrefetch), _MM_HINT_T0);
      _mm_prefetch(reinterpret_cast<const char*>(pinhole_rgba + t[kPrefetch].offset), _MM_HINT_T0);
      _mm_prefetch(reinterpret_cast<const char*>(pinhole_rgba + t[kPrefetch].offset + row_below), _MM_HINT_T0);
    }
    const __m256i taps04 = _mm256_inserti128_si256(
        _mm256_castsi128_si256(_mm_loadu_si128(reinterpret_cast<const __m128i*>(t))),
        _mm_loadu_si128(reinterpret_cast<const __m128i*>(t + 4)), 1);
    const __m256i taps26 = _mm256_inserti128_si256(
        _mm256_castsi128_si256(_mm_loadu_si128(reinterpret_cast<const __m128i*>(t + 2))),
        _mm_loadu_si128(reinterpret_cast<const __m128i*>(t + 6)), 1);
    __m256i a = SamplePair(pinhole_rgba, row_below, t[0].offset, t[4].offset,
                           _mm256_shuffle_epi8(taps04, vertical0), _mm256_shuffle_epi8(taps04, horizontal0));
    __m256i b = SamplePair(pinhole_rgba, row_below, t[1].offset, t[5].offset,
                           _mm256_shuffle_epi8(taps04, vertical1), _mm256_shuffle_epi8(taps04, horizontal1));
    __m256i c = SamplePair(pinhole_rgba, row_below, t[2].offset, t[6].offset,
                           _mm256_shuffle_epi8(taps26, vertical0), _mm256_shuffle_epi8(taps26, horizontal0));
    __m256i d = SamplePair(pinhole_rgba, row_below, t[3].offset, t[7].offset,
                           _mm256_shuffle_epi8(taps26, vertical1), _mm256_shuffle_epi8(taps26, horizontal1));
    if (kNoise) {
      if (i % SensorNoise::kRunPixels == 0) run = noise->Run(seed, i / SensorNoise::kRunPixels);
      const int32_t* n = run + 4 * (i % SensorNoise::kRunPixels);
      a = _mm256_add_epi32(a, NoisePair(n, 0)), b = _mm256_add_epi32(b, NoisePair(n, 1));
      c = _mm256_add_epi32(c, NoisePair(n, 2)), d = _mm256_add_epi32(d, NoisePair(n, 3));
    }
    a = _mm256_srai_epi32(_mm256_add_epi32(a, half), SensorNoise::kFracBits);
    b = _mm256_srai_epi32(_mm256_add_epi32(b, half), SensorNoise::kFracBits);
    c = _mm256_srai_epi32(_mm256_add_epi32(c, half), SensorNoise::kFracBits);
    d = _mm256_srai_epi32(_mm256_add_epi32(d, half), SensorNoise::kFracBits);
    const __m256i bytes = _mm256_packus_epi16(_mm256_packs_epi32(a, b), _mm256_packs_epi32(c, d));
    const __m256i packed = _mm256_permutevar8x32_epi32(_mm256_shuffle_epi8(bytes, drop_alpha), join_halves);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(rgb + 3 * i), packed);
  }
  RemapScalar<kNoise>(pinhole_rgba, row_below, taps, i, count, noise, seed, rgb);
}
#undef IMAV_AVX2
#endif

}  // namespace

bool DistortionMap::Supported(RemapPath path) {
#if defined(__x86_64__) && defined(__GNUC__)
  __builtin_cpu_init();  // in case this runs from a static constructor, before libgcc's own
#endif
  switch (path) {
    case RemapPath::kScalar:
      return true;
    case RemapPath::kSsse3:
#ifdef __SSSE3__
      return __builtin_cpu_supports("ssse3");
#else
      return false;
#endif
    case RemapPath::kAvx2:
#if defined(__x86_64__) && defined(__GNUC__)
      return __builtin_cpu_supports("avx2");
#else
      return false;
#endif
  }
  return false;
}

RemapPath DistortionMap::BestPath() {
  static const RemapPath best = [] {
    for (RemapPath p : {RemapPath::kAvx2, RemapPath::kSsse3}) {
      if (Supported(p)) return p;
    }
    return RemapPath::kScalar;
  }();
  return best;
}

void DistortionMap::Apply(const uint8_t* pinhole_rgba, const SensorNoise* noise, uint64_t noise_seed, uint8_t* rgb,
                          RemapPath path) const {
  if (!Supported(path)) path = RemapPath::kScalar;  // the same bytes, never an illegal instruction
  const ptrdiff_t row_below = -static_cast<ptrdiff_t>(pinhole_.width) * 4;  // GL rows are bottom-up
  const Tap* taps = taps_.data();
  const size_t count = taps_.size();
  switch (path) {
#if defined(__x86_64__) && defined(__GNUC__)
    case RemapPath::kAvx2:
      if (noise) {
        RemapAvx2<true>(pinhole_rgba, row_below, taps, count, noise, noise_seed, rgb);
      } else {
        RemapAvx2<false>(pinhole_rgba, row_below, taps, count, nullptr, noise_seed, rgb);
      }
      return;
#endif
#ifdef __SSSE3__
    case RemapPath::kSsse3:
      if (noise) {
        RemapSsse3<true>(pinhole_rgba, row_below, taps, count, noise, noise_seed, rgb);
      } else {
        RemapSsse3<false>(pinhole_rgba, row_below, taps, count, nullptr, noise_seed, rgb);
      }
      return;
#endif
    default:
      if (noise) {
        RemapScalar<true>(pinhole_rgba, row_below, taps, 0, count, noise, noise_seed, rgb);
      } else {
        RemapScalar<false>(pinhole_rgba, row_below, taps, 0, count, nullptr, noise_seed, rgb);
      }
  }
}

}  // namespace imav::sim
