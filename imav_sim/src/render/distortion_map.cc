#include "imav_sim/render/distortion_map.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#ifdef __SSSE3__
#include <tmmintrin.h>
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
                  {static_cast<uint8_t>(one - wy), static_cast<uint8_t>(wy)}, static_cast<uint16_t>(wx)};
  }
  *map = std::move(m);
  return true;
}

Eigen::Vector2d DistortionMap::Source(int u, int v) const {
  const Tap& t = taps_[static_cast<size_t>(v) * width_ + u];
  const size_t texel = t.offset / 4;
  const int iu = static_cast<int>(texel % pinhole_.width);
  const int iv = pinhole_.height - 1 - static_cast<int>(texel / pinhole_.width);
  return {iu + t.wx / double(1 << kWeightBits), iv + t.vertical[1] / double(1 << kWeightBits)};
}

namespace {

constexpr int kOne = 1 << DistortionMap::kWeightBits;
static_assert(2 * DistortionMap::kWeightBits == SensorNoise::kFracBits, "sample and noise fixed points differ");

// Output pixels [begin, end): the two texels of the source row pair blended vertically, then
// horizontally, plus the noise, rounded and clamped.
template <bool kNoise>
void RemapScalar(const uint8_t* pinhole_rgba, ptrdiff_t row_below, const DistortionMapTap* taps, size_t begin,
                 size_t end, SensorNoise::Stream* stream, uint8_t* rgb) {
  constexpr int32_t kHalf = 1 << (SensorNoise::kFracBits - 1);
  int32_t n[4] = {0, 0, 0, 0};
  for (size_t i = begin; i < end; ++i) {
    const DistortionMapTap t = taps[i];
    const uint8_t* a = pinhole_rgba + t.offset;
    const uint8_t* b = a + row_below;
    if (kNoise) stream->NextTriple(n);
    for (int c = 0; c < 3; ++c) {
      const int32_t left = a[c] * t.vertical[0] + b[c] * t.vertical[1];
      const int32_t right = a[4 + c] * t.vertical[0] + b[4 + c] * t.vertical[1];
      const int32_t value = (left * (kOne - t.wx) + right * t.wx + n[c] + kHalf) >> SensorNoise::kFracBits;
      rgb[3 * i + c] = static_cast<uint8_t>(std::clamp(value, 0, 255));
    }
  }
}

#ifdef __SSSE3__
// The same arithmetic two pixels at a time: each pixel's upper and lower texel pairs interleaved
// byte by byte for pmaddubsw (vertical), regrouped per channel for pmaddwd (horizontal), packed
// with saturation (the clamp).
template <bool kNoise>
void Remap(const uint8_t* pinhole_rgba, ptrdiff_t row_below, const DistortionMapTap* taps, size_t count,
           SensorNoise::Stream stream, uint8_t* rgb) {
  const __m128i half = _mm_set1_epi32(1 << (SensorNoise::kFracBits - 1));
  const __m128i by_channel = _mm_setr_epi8(0, 1, 8, 9, 2, 3, 10, 11, 4, 5, 12, 13, 6, 7, 14, 15);
  const __m128i drop_alpha = _mm_setr_epi8(0, 1, 2, 4, 5, 6, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1);
  auto load_pairs = [](const uint8_t* p, const uint8_t* q) {  // 8 bytes from each
    return _mm_castpd_si128(_mm_loadh_pd(_mm_castsi128_pd(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p))),
                                         reinterpret_cast<const double*>(q)));
  };
  auto horizontal = [&](__m128i vertical, const DistortionMapTap& t) {
    const int32_t weights = static_cast<int32_t>((uint32_t(t.wx) << 16) | uint32_t(kOne - t.wx));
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
#else
template <bool kNoise>
void Remap(const uint8_t* pinhole_rgba, ptrdiff_t row_below, const DistortionMapTap* taps, size_t count,
           SensorNoise::Stream stream, uint8_t* rgb) {
  RemapScalar<kNoise>(pinhole_rgba, row_below, taps, 0, count, &stream, rgb);
}
#endif

}  // namespace

void DistortionMap::Apply(const uint8_t* pinhole_rgba, const SensorNoise* noise, uint64_t noise_seed,
                          uint8_t* rgb) const {
  const ptrdiff_t row_below = -static_cast<ptrdiff_t>(pinhole_.width) * 4;  // GL rows are bottom-up
  if (noise) {
    Remap<true>(pinhole_rgba, row_below, taps_.data(), taps_.size(), noise->Start(noise_seed), rgb);
  } else {
    Remap<false>(pinhole_rgba, row_below, taps_.data(), taps_.size(), SensorNoise::Stream::Silent(), rgb);
  }
}

}  // namespace imav::sim
