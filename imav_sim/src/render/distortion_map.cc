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

bool DistortionMap::Build(const CameraModel& camera, double scale, DistortionMap* map, std::string* error) {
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
  p.cx = 1.0 - std::floor(p.fx * lo.x());
  p.cy = 1.0 - std::floor(p.fy * lo.y());
  p.width = static_cast<int>(std::ceil(p.fx * hi.x() + p.cx)) + 2;
  p.height = static_cast<int>(std::ceil(p.fy * hi.y() + p.cy)) + 2;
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
  const int one = 1 << kWeightBits;
  for (size_t i = 0; i < source.size(); ++i) {
    const double su = p.fx * source[i].x() + p.cx, sv = p.fy * source[i].y() + p.cy;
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
static_assert(3 * SensorNoise::kTableBits <= 64, "a pixel's three noise slices come from one 64-bit draw");
constexpr int32_t kHalf = 1 << (SensorNoise::kFracBits - 1);

// Output pixels [begin, end): the two texels of the source row pair blended vertically, then
// horizontally, plus the noise, rounded and clamped. The reference every other path matches.
template <bool kNoise>
void RemapScalar(const uint8_t* pinhole_rgba, ptrdiff_t row_below, const DistortionMapTap* taps, size_t begin,
                 size_t end, SensorNoise::Stream* stream, uint8_t* rgb) {
  int32_t n[4] = {0, 0, 0, 0};
  for (size_t i = begin; i < end; ++i) {
    const DistortionMapTap t = taps[i];
    const uint8_t* a = pinhole_rgba + t.offset;
    const uint8_t* b = a + row_below;
    if (kNoise) stream->NextTriple(n);
    for (int c = 0; c < 3; ++c) {
      const int32_t left = a[c] * t.vertical[0] + b[c] * t.vertical[1];
      const int32_t right = a[4 + c] * t.vertical[0] + b[4 + c] * t.vertical[1];
      const int32_t value =
          (left * t.horizontal[0] + right * t.horizontal[1] + n[c] + kHalf) >> SensorNoise::kFracBits;
      rgb[3 * i + c] = static_cast<uint8_t>(std::clamp(value, 0, 255));
    }
  }
}

// The noise stream from pixel `begin` on (splitmix64 is counter-based), for the SIMD paths' tails.
SensorNoise::Stream StreamAt(const SensorNoise* noise, uint64_t seed, size_t begin) {
  return noise ? noise->Start(seed + begin * SensorNoise::kIncrement) : SensorNoise::Stream::Silent();
}

#ifdef __SSSE3__
// The same arithmetic two pixels at a time: each pixel's upper and lower texel pairs interleaved
// byte by byte for pmaddubsw (vertical), regrouped per channel for pmaddwd (horizontal), packed
// with saturation (the clamp).
template <bool kNoise>
void RemapSsse3(const uint8_t* pinhole_rgba, ptrdiff_t row_below, const DistortionMapTap* taps, size_t count,
                SensorNoise::Stream stream, uint8_t* rgb) {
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
  int32_t n[4] = {0, 0, 0, 0};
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
    if (kNoise) {
      stream.NextTriple(n);
      si = _mm_add_epi32(si, _mm_setr_epi32(n[0], n[1], n[2], 0));  // from registers, not memory
      stream.NextTriple(n);
      sj = _mm_add_epi32(sj, _mm_setr_epi32(n[0], n[1], n[2], 0));
    }
    si = _mm_srai_epi32(_mm_add_epi32(si, half), SensorNoise::kFracBits);
    sj = _mm_srai_epi32(_mm_add_epi32(sj, half), SensorNoise::kFracBits);
    const __m128i bytes = _mm_shuffle_epi8(_mm_packus_epi16(_mm_packs_epi32(si, sj), si), drop_alpha);
    _mm_storel_epi64(reinterpret_cast<__m128i*>(rgb + 3 * i), bytes);
  }
  RemapScalar<kNoise>(pinhole_rgba, row_below, taps, i, count, &stream, rgb);
}
#endif

#if defined(__x86_64__) && defined(__GNUC__)
#define IMAV_AVX2 __attribute__((target("avx2"), always_inline)) inline

// 64-bit lanes times a constant modulo 2^64 from 32-bit products (AVX2 has no 64-bit multiply).
IMAV_AVX2 __m256i MulConstant64(__m256i z, uint64_t c) {
  const __m256i lo = _mm256_set1_epi64x(static_cast<int64_t>(c & 0xffffffffu));
  const __m256i hi = _mm256_set1_epi64x(static_cast<int64_t>(c >> 32));
  const __m256i cross = _mm256_add_epi64(_mm256_mul_epu32(_mm256_srli_epi64(z, 32), lo), _mm256_mul_epu32(z, hi));
  return _mm256_add_epi64(_mm256_mul_epu32(z, lo), _mm256_slli_epi64(cross, 32));
}

// SensorNoise::Stream::NextTriple's splitmix64 mix, four draws at once.
IMAV_AVX2 __m256i Splitmix64(__m256i z) {
  z = MulConstant64(_mm256_xor_si256(z, _mm256_srli_epi64(z, 30)), 0xBF58476D1CE4E5B9ull);
  z = MulConstant64(_mm256_xor_si256(z, _mm256_srli_epi64(z, 27)), 0x94D049BB133111EBull);
  return _mm256_xor_si256(z, _mm256_srli_epi64(z, 31));
}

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

// The noise is drawn ahead in blocks of kNoiseGroups groups of eight pixels i..i+7, each group as
// four registers of two pixels (r, g, b and a spare lane per half) in the order the remap adds
// them: (i, i+4), (i+2, i+6), (i+1, i+5), (i+3, i+7). Pixel k's draw is draw k + 1 of the stream.
// How many pixels ahead the remap prefetches its taps and their texel rows: the hardware
// prefetchers alone leave it waiting on them (about 15 % of its time on the development machine).
constexpr size_t kPrefetch = 256;
constexpr size_t kNoiseGroups = 32;  // even: DrawNoiseAvx512 draws two at a time
using NoiseDraw = void (*)(const int32_t* table, uint64_t seed, size_t first_pixel, size_t groups, __m256i* out);

// Four draws at a time, of pixels (i, i+1, i+4, i+5) and (i+2, i+3, i+6, i+7), so that the 128-bit-
// lane unpacks give the block's registers; one vpgatherdd per two pixels.
__attribute__((target("avx2"))) void DrawNoiseAvx2(const int32_t* table, uint64_t seed, size_t first_pixel,
                                                   size_t groups, __m256i* out) {
  auto state = [&](uint64_t pixel) {
    return static_cast<int64_t>(seed + (first_pixel + pixel + 1) * SensorNoise::kIncrement);
  };
  __m256i ab = _mm256_setr_epi64x(state(0), state(1), state(4), state(5));
  __m256i cd = _mm256_setr_epi64x(state(2), state(3), state(6), state(7));
  const __m256i advance = _mm256_set1_epi64x(static_cast<int64_t>(8 * SensorNoise::kIncrement));
  const __m256i slice = _mm256_set1_epi64x(0xfff), slice1 = _mm256_set1_epi64x(0xfff00000000ll);
  for (size_t g = 0; g < groups; ++g, out += 4) {
    for (int k = 0; k < 2; ++k) {
      const __m256i z = Splitmix64(k == 0 ? ab : cd);
      const __m256i slices01 =
          _mm256_or_si256(_mm256_and_si256(z, slice), _mm256_and_si256(_mm256_slli_epi64(z, 20), slice1));
      const __m256i slices2 = _mm256_and_si256(_mm256_srli_epi64(z, 24), slice);
      out[k] = _mm256_i32gather_epi32(table, _mm256_unpacklo_epi64(slices01, slices2), 4);
      out[2 + k] = _mm256_i32gather_epi32(table, _mm256_unpackhi_epi64(slices01, slices2), 4);
    }
    ab = _mm256_add_epi64(ab, advance);
    cd = _mm256_add_epi64(cd, advance);
  }
}

// The same draws eight at a time with vpmullq, and the samples of sixteen pixels with three
// 16-lane gathers (r and g of pixels 0-7, of 8-15, b of all), shuffled into the block's order.
// Vector-extension arithmetic: GCC 12's AVX-512 shift, unpack and gather intrinsics trip its own
// -Wmaybe-uninitialized.
__attribute__((target("avx2,avx512f,avx512dq"))) void DrawNoiseAvx512(
    const int32_t* table, uint64_t seed, size_t first_pixel, size_t groups, __m256i* out) {
  using U64x8 = uint64_t __attribute__((vector_size(64)));
  using U32x16 = uint32_t __attribute__((vector_size(64)));
  auto state = [&](uint64_t pixel) { return seed + (first_pixel + pixel + 1) * SensorNoise::kIncrement; };
  U64x8 s = {state(0), state(1), state(2), state(3), state(4), state(5), state(6), state(7)};
  const __m512i zero = _mm512_setzero_si512();
  // Blocks hold an even number of groups, so drawing one group more stays inside.
  for (size_t g = 0; g < groups; g += 2, out += 8) {
    // Slices 0 and 1 of pixel p's draw in dwords 2p and 2p + 1, slice 2 in dword 2p.
    U32x16 rg[2], b[2];
    for (int k = 0; k < 2; ++k) {
      U64x8 z = (s ^ (s >> 30)) * 0xBF58476D1CE4E5B9ull;
      z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
      z ^= z >> 31;
      rg[k] = reinterpret_cast<U32x16>((z & 0xfff) | ((z << 20) & 0xfff00000000ull));
      b[k] = reinterpret_cast<U32x16>((z >> 24) & 0xfff);
      s += 8 * SensorNoise::kIncrement;
    }
    const U32x16 blue_index = __builtin_shuffle(b[0], b[1], U32x16{0, 2, 4, 6, 8, 10, 12, 14,  //
                                                                   16, 18, 20, 22, 24, 26, 28, 30});
    U32x16 samples[3];
    for (int k = 0; k < 3; ++k) {
      const __m512i index = reinterpret_cast<__m512i>(k < 2 ? rg[k] : blue_index);
      samples[k] = reinterpret_cast<U32x16>(_mm512_mask_i32gather_epi32(zero, 0xffff, index, table, 4));
    }
    // Per group, pixels (i, i+4, i+2, i+6) and (i+1, i+5, i+3, i+7), each as r, g, b, b.
    const U32x16 first0 = __builtin_shuffle(samples[0], samples[2],  //
                                            U32x16{0, 1, 16, 16, 8, 9, 20, 20, 4, 5, 18, 18, 12, 13, 22, 22});
    const U32x16 second0 = __builtin_shuffle(samples[0], samples[2],  //
                                             U32x16{2, 3, 17, 17, 10, 11, 21, 21, 6, 7, 19, 19, 14, 15, 23, 23});
    const U32x16 first1 = __builtin_shuffle(samples[1], samples[2],  //
                                            U32x16{0, 1, 24, 24, 8, 9, 28, 28, 4, 5, 26, 26, 12, 13, 30, 30});
    const U32x16 second1 = __builtin_shuffle(samples[1], samples[2],  //
                                             U32x16{2, 3, 25, 25, 10, 11, 29, 29, 6, 7, 27, 27, 14, 15, 31, 31});
    _mm512_storeu_si512(out, reinterpret_cast<__m512i>(first0));
    _mm512_storeu_si512(out + 2, reinterpret_cast<__m512i>(second0));
    _mm512_storeu_si512(out + 4, reinterpret_cast<__m512i>(first1));
    _mm512_storeu_si512(out + 6, reinterpret_cast<__m512i>(second1));
  }
}

// Eight pixels an iteration, one per 128-bit half of four registers: a = (i, i+4), b = (i+1, i+5),
// c = (i+2, i+6), d = (i+3, i+7), so that two packs put pixels i..i+3 in the low half and i+4..i+7
// in the high one. Per pixel: its upper and lower 16 texel bytes interleaved for pmaddubsw
// (vertical), regrouped per channel for pmaddwd (horizontal), the weights shuffled out of the
// taps; the noise from blocks that `draw` fills ahead.
template <bool kNoise>
__attribute__((target("avx2"))) void RemapAvx2(const uint8_t* pinhole_rgba, ptrdiff_t row_below,
                                               const DistortionMapTap* taps, size_t count, const SensorNoise* noise,
                                               uint64_t seed, NoiseDraw draw, uint8_t* rgb) {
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
  __m256i noise_block[4 * kNoiseGroups];
  size_t i = 0;
  // Stores write 32 bytes for 24: stop while three more pixels remain so they stay in the image.
  for (; i + 11 <= count; i += 8) {
    const size_t group = (i / 8) % kNoiseGroups;
    if (kNoise && group == 0) draw(noise->table(), seed, i, std::min(kNoiseGroups, (count - i) / 8), noise_block);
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
      const __m256i* n = noise_block + 4 * group;
      a = _mm256_add_epi32(a, n[0]), c = _mm256_add_epi32(c, n[1]);
      b = _mm256_add_epi32(b, n[2]), d = _mm256_add_epi32(d, n[3]);
    }
    a = _mm256_srai_epi32(_mm256_add_epi32(a, half), SensorNoise::kFracBits);
    b = _mm256_srai_epi32(_mm256_add_epi32(b, half), SensorNoise::kFracBits);
    c = _mm256_srai_epi32(_mm256_add_epi32(c, half), SensorNoise::kFracBits);
    d = _mm256_srai_epi32(_mm256_add_epi32(d, half), SensorNoise::kFracBits);
    const __m256i bytes = _mm256_packus_epi16(_mm256_packs_epi32(a, b), _mm256_packs_epi32(c, d));
    const __m256i packed = _mm256_permutevar8x32_epi32(_mm256_shuffle_epi8(bytes, drop_alpha), join_halves);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(rgb + 3 * i), packed);
  }
  SensorNoise::Stream stream = StreamAt(noise, seed, i);
  RemapScalar<kNoise>(pinhole_rgba, row_below, taps, i, count, &stream, rgb);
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
    case RemapPath::kAvx512:
#if defined(__x86_64__) && defined(__GNUC__)
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("avx512f") &&
             __builtin_cpu_supports("avx512dq");
#else
      return false;
#endif
  }
  return false;
}

RemapPath DistortionMap::BestPath() {
  static const RemapPath best = [] {
    for (RemapPath p : {RemapPath::kAvx512, RemapPath::kAvx2, RemapPath::kSsse3}) {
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
    case RemapPath::kAvx512:
    case RemapPath::kAvx2:
      if (noise) {
        RemapAvx2<true>(pinhole_rgba, row_below, taps, count, noise, noise_seed,
                        path == RemapPath::kAvx512 ? DrawNoiseAvx512 : DrawNoiseAvx2, rgb);
      } else {
        RemapAvx2<false>(pinhole_rgba, row_below, taps, count, nullptr, noise_seed, nullptr, rgb);
      }
      return;
#endif
#ifdef __SSSE3__
    case RemapPath::kSsse3:
      if (noise) {
        RemapSsse3<true>(pinhole_rgba, row_below, taps, count, noise->Start(noise_seed), rgb);
      } else {
        RemapSsse3<false>(pinhole_rgba, row_below, taps, count, SensorNoise::Stream::Silent(), rgb);
      }
      return;
#endif
    default: {
      SensorNoise::Stream stream = StreamAt(noise, noise_seed, 0);
      if (noise) {
        RemapScalar<true>(pinhole_rgba, row_below, taps, 0, count, &stream, rgb);
      } else {
        RemapScalar<false>(pinhole_rgba, row_below, taps, 0, count, &stream, rgb);
      }
    }
  }
}

}  // namespace imav::sim
