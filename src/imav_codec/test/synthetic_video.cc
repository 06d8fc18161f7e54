#include "synthetic_video.h"

#include <algorithm>
#include <cmath>
#include <random>

namespace imav::codec::testing {
namespace {

constexpr int kTextureSide = 1024;  // a power of two: coordinates wrap with a mask
constexpr int kMask = kTextureSide - 1;

std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

std::uint8_t Clamp8(double v) { return static_cast<std::uint8_t>(v < 0 ? 0 : (v > 255 ? 255 : std::lround(v))); }

}  // namespace

SyntheticVideo::SyntheticVideo(int width, int height, std::uint64_t seed)
    : width_(width), height_(height), seed_(seed), texture_(static_cast<std::size_t>(kTextureSide) * kTextureSide * 3) {
  std::mt19937_64 rng(seed);  // raw 64-bit draws only: the same on every standard library
  auto uniform = [&rng](double lo, double hi) { return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53; };

  // Value noise, octaves of cell 256 down to 4 px, tiled: a lattice per channel for the coarse
  // octaves, one for all three below 32 px (fine detail is mostly brightness, as in real scenes).
  std::vector<double> value(static_cast<std::size_t>(kTextureSide) * kTextureSide * 3, 128.0);
  const int cells[] = {256, 128, 64, 32, 16, 8, 4};
  const double amplitude[] = {55, 40, 32, 24, 18, 13, 9};
  for (int o = 0; o < 7; ++o) {
    const int cell = cells[o];
    const int n = kTextureSide / cell;
    std::vector<double> lattice(static_cast<std::size_t>(n) * n * 3);
    for (double& l : lattice) l = uniform(-amplitude[o], amplitude[o]);
    for (int y = 0; y < kTextureSide; ++y) {
      const int gy = y / cell;
      double fy = static_cast<double>(y % cell) / cell;
      fy = fy * fy * (3 - 2 * fy);
      for (int x = 0; x < kTextureSide; ++x) {
        const int gx = x / cell;
        double fx = static_cast<double>(x % cell) / cell;
        fx = fx * fx * (3 - 2 * fx);
        for (int c = 0; c < 3; ++c) {
          const int lc = cell < 32 ? 0 : c;
          auto at = [&](int i, int j) { return lattice[(static_cast<std::size_t>(j % n) * n + i % n) * 3 + lc]; };
          const double top = at(gx, gy) * (1 - fx) + at(gx + 1, gy) * fx;
          const double bottom = at(gx, gy + 1) * (1 - fx) + at(gx + 1, gy + 1) * fx;
          value[(static_cast<std::size_t>(y) * kTextureSide + x) * 3 + c] += top * (1 - fy) + bottom * fy;
        }
      }
    }
  }
  // Rectangles with hard edges: solid patches, and painted frames (red like the door's, blue like
  // the window's) as outlines.
  for (int r = 0; r < 90; ++r) {
    const int w = static_cast<int>(uniform(16, 220));
    const int h = static_cast<int>(uniform(16, 220));
    const int x0 = static_cast<int>(uniform(0, kTextureSide));
    const int y0 = static_cast<int>(uniform(0, kTextureSide));
    const double kind = uniform(0, 1);
    double rgb[3] = {uniform(20, 235), uniform(20, 235), uniform(20, 235)};
    int thickness = 1 << 30;  // solid
    if (kind < 0.15) {
      rgb[0] = 200, rgb[1] = 30, rgb[2] = 35, thickness = static_cast<int>(uniform(5, 14));
    } else if (kind < 0.3) {
      rgb[0] = 30, rgb[1] = 60, rgb[2] = 200, thickness = static_cast<int>(uniform(5, 14));
    }
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        if (std::min(std::min(x, w - 1 - x), std::min(y, h - 1 - y)) >= thickness) continue;
        const std::size_t i = (static_cast<std::size_t>((y0 + y) & kMask) * kTextureSide + ((x0 + x) & kMask)) * 3;
        for (int c = 0; c < 3; ++c) value[i + c] = 0.35 * value[i + c] + 0.65 * rgb[c] + 0.35 * (value[i + c] - 128);
      }
    }
  }
  for (std::size_t i = 0; i < value.size(); ++i) texture_[i] = Clamp8(value[i]);
}

RgbImage SyntheticVideo::Frame(int k) const {
  RgbImage image(width_, height_);
  constexpr double kTwoPi = 6.283185307179586;
  // The camera: texture pixels per image pixel (the 640-wide view at every size), its path.
  const double scale = 640.0 / width_ * (1.0 + 0.04 * std::sin(kTwoPi * k / 120.0));
  const double ox = 3.1 * k + 25.0 * std::sin(kTwoPi * k / 97.0);
  const double oy = 0.7 * k + 12.0 * std::sin(kTwoPi * k / 71.0);
  // An object crossing the view: a disk with a checker pattern.
  const double cx = width_ * (0.5 + 0.35 * std::sin(kTwoPi * k / 83.0));
  const double cy = height_ * (0.5 + 0.3 * std::cos(kTwoPi * k / 59.0));
  const double radius = 32.0 * width_ / 640.0;
  const std::uint64_t frame_seed = SplitMix64(seed_ * 1000003ull + static_cast<std::uint64_t>(k));
  for (int y = 0; y < height_; ++y) {
    std::uint8_t* row = image.data.data() + static_cast<std::size_t>(y) * width_ * 3;
    const double v = oy + y * scale;
    const double fv = std::floor(v);
    const int v0 = static_cast<int>(fv) & kMask;
    const int v1 = (v0 + 1) & kMask;
    const int wy = static_cast<int>((v - fv) * 256);
    for (int x = 0; x < width_; ++x) {
      const double u = ox + x * scale;
      const double fu = std::floor(u);
      const int u0 = static_cast<int>(fu) & kMask;
      const int u1 = (u0 + 1) & kMask;
      const int wx = static_cast<int>((u - fu) * 256);
      const std::uint8_t* t00 = &texture_[(static_cast<std::size_t>(v0) * kTextureSide + u0) * 3];
      const std::uint8_t* t01 = &texture_[(static_cast<std::size_t>(v0) * kTextureSide + u1) * 3];
      const std::uint8_t* t10 = &texture_[(static_cast<std::size_t>(v1) * kTextureSide + u0) * 3];
      const std::uint8_t* t11 = &texture_[(static_cast<std::size_t>(v1) * kTextureSide + u1) * 3];
      int px[3];
      for (int c = 0; c < 3; ++c) {
        const int top = t00[c] * (256 - wx) + t01[c] * wx;
        const int bottom = t10[c] * (256 - wx) + t11[c] * wx;
        px[c] = (top * (256 - wy) + bottom * wy + (1 << 15)) >> 16;
      }
      const double dx = x - cx;
      const double dy = y - cy;
      if (dx * dx + dy * dy < radius * radius) {
        const bool dark = ((static_cast<int>(std::floor(dx / (radius / 3))) + static_cast<int>(std::floor(dy / (radius / 3)))) & 1) != 0;
        px[0] = dark ? 60 : 240, px[1] = dark ? 50 : 220, px[2] = dark ? 20 : 40;
      }
      const std::uint64_t noise = SplitMix64(frame_seed ^ (static_cast<std::uint64_t>(y) * width_ + x));
      const int common = static_cast<int>((noise >> 48) % 7) - 3;  // -3..3, in every channel
      for (int c = 0; c < 3; ++c) {
        const int n = common + static_cast<int>((noise >> (16 * c)) % 3) - 1;  // and -1..1 of its own
        const int value = px[c] + n;
        row[3 * x + c] = static_cast<std::uint8_t>(value < 0 ? 0 : (value > 255 ? 255 : value));
      }
    }
  }
  return image;
}

std::vector<RgbImage> SyntheticVideo::Frames(int count) const {
  std::vector<RgbImage> frames;
  frames.reserve(count);
  for (int k = 0; k < count; ++k) frames.push_back(Frame(k));
  return frames;
}

std::vector<RgbView> Views(const std::vector<RgbImage>& images) {
  std::vector<RgbView> views;
  for (const RgbImage& i : images) views.push_back(i.View());
  return views;
}

double Psnr(const RgbImage& a, const RgbImage& b) {
  if (a.data.size() != b.data.size() || a.data.empty()) return -1;
  double se = 0;
  for (std::size_t i = 0; i < a.data.size(); ++i) {
    const double d = static_cast<double>(a.data[i]) - b.data[i];
    se += d * d;
  }
  if (se == 0) return 99.0;
  return 10.0 * std::log10(255.0 * 255.0 * a.data.size() / se);
}

std::uint64_t Fnv1a(const std::uint8_t* data, std::size_t size, std::uint64_t hash) {
  for (std::size_t i = 0; i < size; ++i) hash = (hash ^ data[i]) * 1099511628211ull;
  return hash;
}

}  // namespace imav::codec::testing
