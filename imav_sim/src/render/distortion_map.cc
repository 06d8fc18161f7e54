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
constexpr int32_t kHalf = 1 << (SensorNoise::kFracBits - 1);

// Noise samples [first, first + count) of the frame with `key` into `out` (3 per pixel, r g b).
using SampleDraw = void (*)(const SensorNoise& noise, const SensorNoise::Key& key, uint64_t first, size_t count,
                            int32_t* out);

void DrawSoftware(const SensorNoise& noise, const SensorNoise::Key& key, uint64_t first, size_t count, int32_t* out) {
  noise.Draw(key, first, count, out);
}

// Output pixels [begin, end): the two texels of the source row pair blended vertically, then
// horizontally, plus the noise, rounded and clamped. The reference every other path matches.
template <bool kNoise>
void RemapScalar(const uint8_t* pinhole_rgba, ptrdiff_t row_below, const DistortionMapTap* taps, size_t begin,
                 size_t end, const SensorNoise* noise, const SensorNoise::Key& key, SampleDraw draw, uint8_t* rgb) {
  constexpr size_t kChunk = 64;
  int32_t n[3 * kChunk] = {};
  for (size_t first = begin; first < end; first += kChunk) {
    const size_t last = std::min(end, first + kChunk);
    if (kNoise) draw(*noise, key, 3 * first, 3 * (last - first), n);
    for (size_t i = first; i < last; ++i) {
      const DistortionMapTap t = taps[i];
      const uint8_t* a = pinhole_rgba + t.offset;
      const uint8_t* b = a + row_below;
      for (int c = 0; c < 3; ++c) {
        const int32_t left = a[c] * t.vertical[0] + b[c] * t.vertical[1];
        const int32_t right = a[4 + c] * t.vertical[0] + b[4 + c] * t.vertical[1];
        const int32_t sample = kNoise ? n[3 * (i - first) + c] : 0;
        const int32_t value = (left * t.horizontal[0] + right * t.horizontal[1] + sample + kHalf) >> SensorNoise::kFracBits;
        rgb[3 * i + c] = static_cast<uint8_t>(std::clamp(value, 0, 255));
      }
    }
  }
}

#if defined(__x86_64__) && defined(__GNUC__)
// SensorNoise::Draw with the AES instructions (aesenc is one ARS round).
__attribute__((target("aes"))) void DrawAesNi(const SensorNoise& noise, const SensorNoise::Key& key, uint64_t first,
                                              size_t count, int32_t* out) {
  __m128i round[6];
  for (int r = 0; r < 6; ++r) round[r] = _mm_load_si128(reinterpret_cast<const __m128i*>(key.round[r]));
  alignas(16) uint16_t words[8];
  for (size_t i = 0; i < count;) {
    const uint64_t s = first + i;
    __m128i x = _mm_xor_si128(_mm_set_epi64x(0, static_cast<int64_t>(s / 8)), round[0]);
    for (int r = 1; r < 5; ++r) x = _mm_aesenc_si128(x, round[r]);
    _mm_store_si128(reinterpret_cast<__m128i*>(words), _mm_aesenclast_si128(x, round[5]));
    for (unsigned w = static_cast<unsigned>(s % 8); w < 8 && i < count; ++w, ++i) out[i] = noise.Sample(words[w]);
  }
}
#endif

#ifdef __SSSE3__
// The same arithmetic two pixels at a time: each pixel's upper and lower texel pairs interleaved
// byte by byte for pmaddubsw (vertical), regrouped per channel for pmaddwd (horizontal), packed
// with saturation (the clamp). The noise is drawn ahead for kChunk pixels.
template <bool kNoise>
void RemapSsse3(const uint8_t* pinhole_rgba, ptrdiff_t row_below, const DistortionMapTap* taps, size_t count,
                const SensorNoise* noise, const SensorNoise::Key& key, SampleDraw draw, uint8_t* rgb) {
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
  constexpr size_t kChunk = 256;  // even: pairs never straddle two
  int32_t n[3 * kChunk + 1] = {};  // a pixel's 16-byte load reads the next one's red (the alpha lane)
  size_t i = 0;
  // Stores write 8 bytes for 6: stop one pair early so the last ones stay inside the image.
  for (; i + 3 < count; i += 2) {
    if (kNoise && i % kChunk == 0) draw(*noise, key, 3 * i, 3 * std::min(kChunk, count - i), n);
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
      const int32_t* ni = n + 3 * (i % kChunk);
      si = _mm_add_epi32(si, _mm_loadu_si128(reinterpret_cast<const __m128i*>(ni)));
      sj = _mm_add_epi32(sj, _mm_loadu_si128(reinterpret_cast<const __m128i*>(ni + 3)));
    }
    si = _mm_srai_epi32(_mm_add_epi32(si, half), SensorNoise::kFracBits);
    sj = _mm_srai_epi32(_mm_add_epi32(sj, half), SensorNoise::kFracBits);
    const __m128i bytes = _mm_shuffle_epi8(_mm_packus_epi16(_mm_packs_epi32(si, sj), si), drop_alpha);
    _mm_storel_epi64(reinterpret_cast<__m128i*>(rgb + 3 * i), bytes);
  }
  RemapScalar<kNoise>(pinhole_rgba, row_below, taps, i, count, noise, key, draw, rgb);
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

// Eight pixels i..i+7 before the noise, one per 128-bit half of four registers: a = (i, i+4),
// b = (i+1, i+5), c = (i+2, i+6), d = (i+3, i+7), so that two packs put pixels i..i+3 in the low
// half and i+4..i+7 in the high one. The weights are shuffled out of the taps.
struct EightPixels {
  __m256i a, b, c, d;
};
// How many pixels ahead the remap prefetches its taps and their texel rows: the hardware
// prefetchers alone leave it waiting on them (about 15 % of its time on the development machine).
constexpr size_t kPrefetch = 256;

IMAV_AVX2 EightPixels SampleEight(const uint8_t* pinhole_rgba, ptrdiff_t row_below, const DistortionMapTap* t,
                                  bool prefetch) {
  static_assert(sizeof(DistortionMapTap) == 8, "the weight shuffles assume 8-byte taps");
  // The vertical byte pair and the zero-extended horizontal weights of the first (0) or the
  // second (1) tap in each half.
  const __m256i vertical0 = _mm256_set1_epi16(0x0504), vertical1 = _mm256_set1_epi16(0x0d0c);
  const __m256i horizontal0 = _mm256_set1_epi32(static_cast<int32_t>(0x80078006u));
  const __m256i horizontal1 = _mm256_set1_epi32(static_cast<int32_t>(0x800f800eu));
  if (prefetch) {
    _mm_prefetch(reinterpret_cast<const char*>(t + kPrefetch), _MM_HINT_T0);
    _mm_prefetch(reinterpret_cast<const char*>(pinhole_rgba + t[kPrefetch].offset), _MM_HINT_T0);
    _mm_prefetch(reinterpret_cast<const char*>(pinhole_rgba + t[kPrefetch].offset + row_below), _MM_HINT_T0);
  }
  const __m256i taps04 =
      _mm256_inserti128_si256(_mm256_castsi128_si256(_mm_loadu_si128(reinterpret_cast<const __m128i*>(t))),
                              _mm_loadu_si128(reinterpret_cast<const __m128i*>(t + 4)), 1);
  const __m256i taps26 =
      _mm256_inserti128_si256(_mm256_castsi128_si256(_mm_loadu_si128(reinterpret_cast<const __m128i*>(t + 2))),
                              _mm_loadu_si128(reinterpret_cast<const __m128i*>(t + 6)), 1);
  EightPixels e;
  e.a = SamplePair(pinhole_rgba, row_below, t[0].offset, t[4].offset, _mm256_shuffle_epi8(taps04, vertical0),
                   _mm256_shuffle_epi8(taps04, horizontal0));
  e.b = SamplePair(pinhole_rgba, row_below, t[1].offset, t[5].offset, _mm256_shuffle_epi8(taps04, vertical1),
                   _mm256_shuffle_epi8(taps04, horizontal1));
  e.c = SamplePair(pinhole_rgba, row_below, t[2].offset, t[6].offset, _mm256_shuffle_epi8(taps26, vertical0),
                   _mm256_shuffle_epi8(taps26, horizontal0));
  e.d = SamplePair(pinhole_rgba, row_below, t[3].offset, t[7].offset, _mm256_shuffle_epi8(taps26, vertical1),
                   _mm256_shuffle_epi8(taps26, horizontal1));
  return e;
}

// Rounds, clamps and stores eight pixels (32 bytes for 24: three more pixels must follow in rgb).
IMAV_AVX2 void StoreEight(EightPixels e, uint8_t* rgb) {
  const __m256i half = _mm256_set1_epi32(kHalf);
  const __m256i drop_alpha = _mm256_setr_epi8(0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, -1, -1, -1, -1,  //
                                              0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, -1, -1, -1, -1);
  const __m256i join_halves = _mm256_setr_epi32(0, 1, 2, 4, 5, 6, 3, 7);
  const __m256i a = _mm256_srai_epi32(_mm256_add_epi32(e.a, half), SensorNoise::kFracBits);
  const __m256i b = _mm256_srai_epi32(_mm256_add_epi32(e.b, half), SensorNoise::kFracBits);
  const __m256i c = _mm256_srai_epi32(_mm256_add_epi32(e.c, half), SensorNoise::kFracBits);
  const __m256i d = _mm256_srai_epi32(_mm256_add_epi32(e.d, half), SensorNoise::kFracBits);
  const __m256i bytes = _mm256_packus_epi16(_mm256_packs_epi32(a, b), _mm256_packs_epi32(c, d));
  const __m256i packed = _mm256_permutevar8x32_epi32(_mm256_shuffle_epi8(bytes, drop_alpha), join_halves);
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(rgb), packed);
}

// The natural-order samples of pixels p and q in the two halves (each pixel's fourth lane is the
// next pixel's red: its alpha lane).
IMAV_AVX2 __m256i SamplesOf(const int32_t* n, size_t p, size_t q) {
  return _mm256_inserti128_si256(_mm256_castsi128_si256(_mm_loadu_si128(reinterpret_cast<const __m128i*>(n + 3 * p))),
                                 _mm_loadu_si128(reinterpret_cast<const __m128i*>(n + 3 * q)), 1);
}

// Eight pixels an iteration; the noise (natural order, AES-NI) drawn ahead for kChunk pixels and
// loaded per pixel (its 16 bytes end in the next pixel's red, the alpha lane).
template <bool kNoise>
__attribute__((target("avx2"))) void RemapAvx2(const uint8_t* pinhole_rgba, ptrdiff_t row_below,
                                               const DistortionMapTap* taps, size_t count, const SensorNoise* noise,
                                               const SensorNoise::Key& key, uint8_t* rgb) {
  constexpr size_t kChunk = 256;  // a multiple of 8
  int32_t n[3 * kChunk + 1] = {};
  size_t i = 0;
  // Stores write 32 bytes for 24: stop while three more pixels remain so they stay in the image.
  for (; i + 11 <= count; i += 8) {
    EightPixels e = SampleEight(pinhole_rgba, row_below, taps + i, i + kPrefetch < count);
    if (kNoise) {
      const size_t o = i % kChunk;
      if (o == 0) DrawAesNi(*noise, key, 3 * i, 3 * std::min(kChunk, count - i), n);
      e.a = _mm256_add_epi32(e.a, SamplesOf(n, o, o + 4));
      e.b = _mm256_add_epi32(e.b, SamplesOf(n, o + 1, o + 5));
      e.c = _mm256_add_epi32(e.c, SamplesOf(n, o + 2, o + 6));
      e.d = _mm256_add_epi32(e.d, SamplesOf(n, o + 3, o + 7));
    }
    StoreEight(e, rgb + 3 * i);
  }
  RemapScalar<kNoise>(pinhole_rgba, row_below, taps, i, count, noise, key, DrawAesNi, rgb);
}

// (GCC 12's intrinsics with an undefined source trip its own -Wuninitialized: zero-masked forms.)
#define IMAV_AVX512 __attribute__((target("avx2,aes,avx512f,avx512bw,avx512vl,avx512vnni,vaes")))

// The noise of 32 pixels (96 samples, four ARS blocks a register) for the remap's registers: 16-bit
// words, register h for pixels 8h..8h+7, dword lane l's even word for a (l < 8) or c, its odd word
// for b or d, as pixel (l / 4) % 2 of that register, channel l % 4 (the alpha lane repeats red).
struct Spread {
  uint16_t index[4][32];
};
constexpr Spread MakeSpread() {
  Spread s{};
  for (int h = 0; h < 4; ++h) {
    const int first_sample = h == 0 || h == 1 ? 0 : 32 * (h - 1);  // of the one or two source registers
    for (int l = 0; l < 16; ++l) {
      for (int odd = 0; odd < 2; ++odd) {
        const int pixel = 8 * h + odd + (l >= 8 ? 2 : 0) + 4 * ((l % 8) / 4);
        const int channel = l % 4 == 3 ? 0 : l % 4;
        s.index[h][2 * l + odd] = static_cast<uint16_t>(3 * pixel + channel - first_sample);
      }
    }
  }
  return s;
}
constexpr Spread kSpread = MakeSpread();

// SensorNoise::Signed of 32 words: the segment's coefficients by vpermw (body, then the tail's
// where bits 10-14 are zero), the quadratic by unsigned high multiplies, then the sign.
IMAV_AVX512 __m512i SignedWords(__m512i x, const __m512i body[3], const __m512i tail[3]) {
  const __mmask32 negative = _mm512_movepi16_mask(x);
  const __mmask32 in_tail = _mm512_testn_epi16_mask(x, _mm512_set1_epi16(0x7C00));
  const __m512i body_index = _mm512_srli_epi16(x, 10), tail_index = _mm512_srli_epi16(x, 5);
  const __m512i f = _mm512_mask_slli_epi16(_mm512_slli_epi16(x, 6), in_tail, x, 11);
  const __m512i c0 =
      _mm512_mask_permutexvar_epi16(_mm512_permutexvar_epi16(body_index, body[0]), in_tail, tail_index, tail[0]);
  const __m512i c1 =
      _mm512_mask_permutexvar_epi16(_mm512_permutexvar_epi16(body_index, body[1]), in_tail, tail_index, tail[1]);
  const __m512i c2 =
      _mm512_mask_permutexvar_epi16(_mm512_permutexvar_epi16(body_index, body[2]), in_tail, tail_index, tail[2]);
  __m512i m = _mm512_add_epi16(_mm512_mulhi_epu16(c2, f), c1);
  m = _mm512_add_epi16(_mm512_mulhi_epu16(m, f), c0);
  return _mm512_mask_sub_epi16(m, negative, _mm512_setzero_si512(), m);
}

// ARS-5 of the four blocks in `counter`'s 128-bit lanes.
IMAV_AVX512 __m512i Ars5(__m512i counter, const __m512i round[6]) {
  __m512i x = _mm512_xor_si512(counter, round[0]);
  for (int r = 1; r < 5; ++r) x = _mm512_aesenc_epi128(x, round[r]);
  return _mm512_aesenclast_epi128(x, round[5]);
}

// The noise of pixels [first, first + 32 * chunks) (first a multiple of 32), 32 pixels at a time:
// three registers of ARS blocks, their words to signed samples, spread to the remap registers'
// layout by vpermw/vpermt2w (see Spread), one register per eight pixels.
IMAV_AVX512 void DrawWordsAvx512(const SensorNoise& noise, const SensorNoise::Key& key, size_t first, size_t chunks,
                                 __m512i* out) {
  __m512i body[3], tail[3], round[6], spread[4];
  for (int k = 0; k < 3; ++k) {
    body[k] = _mm512_loadu_si512(noise.body(k));
    tail[k] = _mm512_loadu_si512(noise.tail(k));
  }
  for (int r = 0; r < 6; ++r) {
    round[r] = _mm512_maskz_broadcast_i32x4(0xffff, _mm_load_si128(reinterpret_cast<const __m128i*>(key.round[r])));
  }
  for (int h = 0; h < 4; ++h) spread[h] = _mm512_loadu_si512(kSpread.index[h]);
  const __m512i four_blocks = _mm512_set_epi64(0, 4, 0, 4, 0, 4, 0, 4);
  const int64_t block = static_cast<int64_t>(first / 32 * 12);
  __m512i counter = _mm512_set_epi64(0, block + 3, 0, block + 2, 0, block + 1, 0, block);
  for (size_t c = 0; c < chunks; ++c, out += 4) {
    __m512i words[3];
    for (int k = 0; k < 3; ++k) {
      words[k] = SignedWords(Ars5(counter, round), body, tail);
      counter = _mm512_add_epi64(counter, four_blocks);
    }
    _mm512_storeu_si512(out, _mm512_permutexvar_epi16(spread[0], words[0]));
    _mm512_storeu_si512(out + 1, _mm512_permutex2var_epi16(words[0], spread[1], words[1]));
    _mm512_storeu_si512(out + 2, _mm512_permutex2var_epi16(words[1], spread[2], words[2]));
    _mm512_storeu_si512(out + 3, _mm512_permutexvar_epi16(spread[3], words[2]));
  }
}

// The AVX2 remap with the noise drawn ahead for kChunk pixels by DrawWordsAvx512 and added times
// 2^shift by vpdpwssd: the even words of an eight-pixel register's low half to a, of its high half
// to c, the odd ones to b and d.
IMAV_AVX512 void RemapAvx512(const uint8_t* pinhole_rgba, ptrdiff_t row_below, const DistortionMapTap* taps,
                             size_t count, const SensorNoise& noise, const SensorNoise::Key& key, uint8_t* rgb) {
  constexpr size_t kChunk = 256;  // a multiple of 32
  __m512i words[kChunk / 8];
  const __m256i even = _mm256_set1_epi32(1 << noise.shift()), odd = _mm256_set1_epi32((1 << noise.shift()) << 16);
  size_t i = 0;
  // Stores write 32 bytes for 24: stop while three more pixels remain so they stay in the image.
  for (; i + 11 <= count; i += 8) {
    const size_t o = i % kChunk;
    if (o == 0) DrawWordsAvx512(noise, key, i, (std::min(kChunk, count - i) + 31) / 32, words);
    EightPixels e = SampleEight(pinhole_rgba, row_below, taps + i, i + kPrefetch < count);
    const __m256i* w = reinterpret_cast<const __m256i*>(words + o / 8);
    e.a = _mm256_dpwssd_epi32(e.a, _mm256_loadu_si256(w), even);
    e.b = _mm256_dpwssd_epi32(e.b, _mm256_loadu_si256(w), odd);
    e.c = _mm256_dpwssd_epi32(e.c, _mm256_loadu_si256(w + 1), even);
    e.d = _mm256_dpwssd_epi32(e.d, _mm256_loadu_si256(w + 1), odd);
    StoreEight(e, rgb + 3 * i);
  }
  RemapScalar<true>(pinhole_rgba, row_below, taps, i, count, &noise, key, DrawAesNi, rgb);
}
#undef IMAV_AVX512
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
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("aes");
#else
      return false;
#endif
    case RemapPath::kAvx512:
#if defined(__x86_64__) && defined(__GNUC__)
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("aes") && __builtin_cpu_supports("avx512f") &&
             __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512vl") &&
             __builtin_cpu_supports("avx512vnni") && __builtin_cpu_supports("vaes");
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
  const SensorNoise::Key key = noise ? SensorNoise::KeyFor(noise_seed) : SensorNoise::Key{};
  switch (path) {
#if defined(__x86_64__) && defined(__GNUC__)
    case RemapPath::kAvx512:
      if (noise) {
        RemapAvx512(pinhole_rgba, row_below, taps, count, *noise, key, rgb);
      } else {
        RemapAvx2<false>(pinhole_rgba, row_below, taps, count, nullptr, key, rgb);
      }
      return;
    case RemapPath::kAvx2:
      if (noise) {
        RemapAvx2<true>(pinhole_rgba, row_below, taps, count, noise, key, rgb);
      } else {
        RemapAvx2<false>(pinhole_rgba, row_below, taps, count, nullptr, key, rgb);
      }
      return;
#endif
#ifdef __SSSE3__
    case RemapPath::kSsse3: {
#if defined(__x86_64__) && defined(__GNUC__)
      const SampleDraw draw = __builtin_cpu_supports("aes") ? DrawAesNi : DrawSoftware;
#else
      const SampleDraw draw = DrawSoftware;
#endif
      if (noise) {
        RemapSsse3<true>(pinhole_rgba, row_below, taps, count, noise, key, draw, rgb);
      } else {
        RemapSsse3<false>(pinhole_rgba, row_below, taps, count, nullptr, key, draw, rgb);
      }
      return;
    }
#endif
    default:
      if (noise) {
        RemapScalar<true>(pinhole_rgba, row_below, taps, 0, count, noise, key, DrawSoftware, rgb);
      } else {
        RemapScalar<false>(pinhole_rgba, row_below, taps, 0, count, nullptr, key, DrawSoftware, rgb);
      }
  }
}

}  // namespace imav::sim
