#include "imav_sim/render/distortion_map.h"

#include <algorithm>
#include <cmath>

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

void DistortionMap::Apply(const uint8_t* pinhole_rgba, SensorNoise* noise, uint8_t* rgb) const {
  // Weights in 1/256 twice: a sample is grey level * 2^16, the noise's fixed point.
  static_assert(2 * kWeightBits == SensorNoise::kFracBits, "sample and noise fixed points differ");
  const size_t row_below = static_cast<size_t>(pinhole_.width) * 4;  // GL rows are bottom-up
  const int32_t half = 1 << (2 * kWeightBits - 1);
  int32_t n[3] = {0, 0, 0};
  const size_t count = taps_.size();
  for (size_t i = 0; i < count; ++i) {
    const Tap t = taps_[i];
    const uint8_t* a = pinhole_rgba + t.offset;
    const uint8_t* b = a - row_below;
    const int32_t wx = t.wx, wy = t.wy, ux = 256 - wx, uy = 256 - wy;
    if (noise) noise->NextTriple(n);
    for (int c = 0; c < 3; ++c) {
      const int32_t top = a[c] * ux + a[4 + c] * wx;
      const int32_t bottom = b[c] * ux + b[4 + c] * wx;
      const int32_t value = (top * uy + bottom * wy + n[c] + half) >> (2 * kWeightBits);
      rgb[3 * i + c] = static_cast<uint8_t>(std::clamp(value, 0, 255));
    }
  }
}

}  // namespace imav::sim
