#include "imav_sim/render/distortion_map.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#ifdef __SSE2__
#include <emmintrin.h>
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
    m.taps_[i] = {static_cast<uint32_t>((static_cast<size_t>(gl_row) * p.width + iu) * 4), static_cast<uint16_t>(wx),
                  static_cast<uint16_t>(wy)};
  }
  *map = std::move(m);
  return true;
}

Eigen::Vector2d DistortionMap::Source(int u, int v) const {
  const Tap& t = taps_[static_cast<size_t>(v) * width_ + u];
  const size_t texel = t.offset / 4;
  const int iu = static_cast<int>(texel % pinhole_.width);
  const int iv = pinhole_.height - 1 - static_cast<int>(texel / pinhole_.width);
  return {iu + t.wx / double(1 << kWeightBits), iv + t.wy / double(1 << kWeightBits)};
}

namespace {

// One output pixel from its tap: the two texels of its source row pair, blended vertically with
// 7 fractional bits kept, then horizontally to 15, plus the noise, rounded and clamped.
#ifdef __SSE2__
// Both texels of a row in one 8-byte load, the vertical blend in 16-bit lanes, the horizontal one
// by pmaddwd in 32-bit lanes, saturating packs for the clamp.
template <bool kNoise>
void RemapPixels(const uint8_t* pinhole_rgba, ptrdiff_t row_below, const DistortionMapTap* taps, size_t count,
                 SensorNoise::Stream stream, uint8_t* rgb) {
  const __m128i zero = _mm_setzero_si128();
  const __m128i half = _mm_set1_epi32(1 << (SensorNoise::kFracBits - 1));
  int32_t n[4] = {0, 0, 0, 0};
  for (size_t i = 0; i < count; ++i) {
    const DistortionMapTap t = taps[i];
    const uint8_t* a = pinhole_rgba + t.offset;
    const __m128i top = _mm_unpacklo_epi8(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(a)), zero);
    const __m128i bottom = _mm_unpacklo_epi8(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(a + row_below)), zero);
    __m128i v = _mm_add_epi16(_mm_mullo_epi16(top, _mm_set1_epi16(static_cast<int16_t>(256 - t.wy))),
                              _mm_mullo_epi16(bottom, _mm_set1_epi16(static_cast<int16_t>(t.wy))));
    v = _mm_srli_epi16(v, 1);                         // 8.7: fits pmaddwd's signed lanes
    v = _mm_unpacklo_epi16(v, _mm_srli_si128(v, 8));  // left/right texel side by side per channel
    const __m128i w = _mm_set1_epi32(static_cast<int32_t>((uint32_t(t.wx) << 16) | uint32_t(256 - t.wx)));
    __m128i sum = _mm_madd_epi16(v, w);
    if (kNoise) {
      stream.NextTriple(n);
      sum = _mm_add_epi32(sum, _mm_setr_epi32(n[0], n[1], n[2], 0));  // from registers, not memory
    }
    sum = _mm_srai_epi32(_mm_add_epi32(sum, half), SensorNoise::kFracBits);
    const uint32_t pixel = static_cast<uint32_t>(_mm_cvtsi128_si32(_mm_packus_epi16(_mm_packs_epi32(sum, zero), zero)));
    std::memcpy(rgb + 3 * i, &pixel, 3);  // little-endian: r, g, b first
  }
}
#else
template <bool kNoise>
void RemapPixels(const uint8_t* pinhole_rgba, ptrdiff_t row_below, const DistortionMapTap* taps, size_t count,
                 SensorNoise::Stream stream, uint8_t* rgb) {
  const int32_t half = 1 << (SensorNoise::kFracBits - 1);
  int32_t n[4] = {0, 0, 0, 0};
  for (size_t i = 0; i < count; ++i) {
    const DistortionMapTap t = taps[i];
    const uint8_t* a = pinhole_rgba + t.offset;
    const uint8_t* b = a + row_below;
    if (kNoise) stream.NextTriple(n);
    for (int c = 0; c < 3; ++c) {
      const int32_t left = (a[c] * (256 - t.wy) + b[c] * t.wy) >> 1;
      const int32_t right = (a[4 + c] * (256 - t.wy) + b[4 + c] * t.wy) >> 1;
      const int32_t value = (left * (256 - t.wx) + right * t.wx + n[c] + half) >> SensorNoise::kFracBits;
      rgb[3 * i + c] = static_cast<uint8_t>(std::clamp(value, 0, 255));
    }
  }
}
#endif

}  // namespace

void DistortionMap::Apply(const uint8_t* pinhole_rgba, const SensorNoise* noise, uint64_t noise_seed,
                          uint8_t* rgb) const {
  static_assert(2 * kWeightBits - 1 == SensorNoise::kFracBits, "sample and noise fixed points differ");
  const ptrdiff_t row_below = -static_cast<ptrdiff_t>(pinhole_.width) * 4;  // GL rows are bottom-up
  if (noise) {
    RemapPixels<true>(pinhole_rgba, row_below, taps_.data(), taps_.size(), noise->Start(noise_seed), rgb);
  } else {
    RemapPixels<false>(pinhole_rgba, row_below, taps_.data(), taps_.size(), SensorNoise::Stream::Silent(), rgb);
  }
}

}  // namespace imav::sim
