#include "imav_imagery/rasteriser.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace imav::imagery {
namespace {

constexpr int kTile = 16;
constexpr int kSuperSamples = 55;  // Fibonacci lattice F(10) = 55 points, generator F(9) = 34
constexpr int kLatticeStep = 34;
constexpr double kGroundExtent = 500.0;

struct Bounds {
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  void Add(const Eigen::Vector2d& p) {
    x0 = std::min(x0, p.x()), y0 = std::min(y0, p.y()), x1 = std::max(x1, p.x()), y1 = std::max(y1, p.y());
  }
  bool Overlaps(const Bounds& o) const { return x0 <= o.x1 && o.x0 <= x1 && y0 <= o.y1 && o.y0 <= y1; }
  bool Empty() const { return x0 > x1; }
};

// Bounds in normalised image coordinates of a rectangle's part in front of the camera (clipped at
// z = 1 cm): a planar convex polygon projects inside the box of its clipped vertices.
Bounds ProjectedBounds(const Surface& s, const CameraPose& pose) {
  Bounds b;
  if (s.unbounded) {
    b.x0 = b.y0 = -1e300, b.x1 = b.y1 = 1e300;
    return b;
  }
  const Eigen::Matrix3d Rt = pose.R_world_cam.transpose();
  std::vector<Eigen::Vector3d> poly = {s.origin, s.origin + s.length_a * s.a, s.origin + s.length_a * s.a + s.length_b * s.b,
                                       s.origin + s.length_b * s.b};
  for (auto& p : poly) p = Rt * (p - pose.position);
  constexpr double kNear = 0.01;
  std::vector<Eigen::Vector3d> clipped;
  for (size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector3d& p = poly[i];
    const Eigen::Vector3d& q = poly[(i + 1) % poly.size()];
    if (p.z() >= kNear) clipped.push_back(p);
    if ((p.z() >= kNear) != (q.z() >= kNear)) {
      const double f = (kNear - p.z()) / (q.z() - p.z());
      clipped.push_back(p + f * (q - p));
    }
  }
  for (const auto& p : clipped) b.Add(Eigen::Vector2d(p.x() / p.z(), p.y() / p.z()));
  return b;
}

// Bilinear read of one mip level at texel coordinates (x, y), wrapping.
Rgb Bilinear(const cv::Mat& img, double x, double y) {
  x -= 0.5, y -= 0.5;
  const double fx = std::floor(x), fy = std::floor(y);
  const float ax = static_cast<float>(x - fx), ay = static_cast<float>(y - fy);
  auto wrap = [](long i, int n) { return static_cast<int>(((i % n) + n) % n); };
  const int x0 = wrap(static_cast<long>(fx), img.cols), x1 = wrap(static_cast<long>(fx) + 1, img.cols);
  const int y0 = wrap(static_cast<long>(fy), img.rows), y1 = wrap(static_cast<long>(fy) + 1, img.rows);
  const cv::Vec3f& a = img.at<cv::Vec3f>(y0, x0);
  const cv::Vec3f& b = img.at<cv::Vec3f>(y0, x1);
  const cv::Vec3f& c = img.at<cv::Vec3f>(y1, x0);
  const cv::Vec3f& d = img.at<cv::Vec3f>(y1, x1);
  Rgb out;
  for (int k = 0; k < 3; ++k) out[k] = (1 - ay) * ((1 - ax) * a[k] + ax * b[k]) + ay * ((1 - ax) * c[k] + ax * d[k]);
  return out;
}

Rgb SampleTexture(const Texture& tex, double s, double t, double footprint_m) {
  const double texels = footprint_m / tex.metres_per_texel;
  const double level = texels > 1.0 ? std::log2(texels) : 0.0;
  const int max_level = static_cast<int>(tex.levels.size()) - 1;
  const int l0 = std::min(static_cast<int>(level), max_level);
  const int l1 = std::min(l0 + 1, max_level);
  const float f = l0 == l1 ? 0.0f : static_cast<float>(level - l0);
  auto at = [&](int l) {
    const double scale = std::ldexp(1.0, -l) / tex.metres_per_texel;
    return Bilinear(tex.levels[l], s * scale, t * scale);
  };
  const Rgb a = at(l0);
  return f > 0.0f ? Rgb((1 - f) * a + f * at(l1)) : a;
}

Rgb Shade(const Scene& scene, const Hit& hit, const Eigen::Vector3d& dir, double pixel_angle) {
  if (hit.surface < 0) {
    const double up = std::clamp(dir.z() * 3.0, 0.0, 1.0);
    return (1.0f - static_cast<float>(up)) * scene.background.horizon + static_cast<float>(up) * scene.background.zenith;
  }
  const Surface& s = scene.surfaces[hit.surface];
  Eigen::Vector3d n = s.Normal();
  const double cos_in = std::abs(n.dot(dir));
  if (n.dot(dir) > 0.0) n = -n;  // the side the ray sees
  Rgb base = s.albedo;
  float luminance_ratio = 1.0f;
  if (s.texture) {
    const double footprint = hit.t * pixel_angle / std::sqrt(std::max(0.05, cos_in));
    base = SampleTexture(*s.texture, hit.s + s.texture_offset.x(), hit.u + s.texture_offset.y(), footprint);
    const float mean = (s.albedo.x() + s.albedo.y() + s.albedo.z()) / 3.0f;
    if (mean > 0.0f) luminance_ratio = (base.x() + base.y() + base.z()) / 3.0f / mean;
  }
  Rgb albedo = base;
  if (hit.paint >= 0) {
    const Paint& p = s.paints[hit.paint];
    albedo = p.albedo * (1.0f + p.texture_mix * (luminance_ratio - 1.0f));
  }
  const Lighting& L = scene.lighting;
  Rgb irradiance = L.ambient;
  const double sun = n.dot(L.towards_sun);
  if (sun > 0.0) {
    bool shadowed = false;
    for (const auto& poly : s.shadows) shadowed |= poly.Contains(Eigen::Vector2d(hit.s, hit.u));
    if (!shadowed) irradiance += static_cast<float>(sun) * L.sun;
  }
  return s.light * albedo.cwiseProduct(irradiance);
}

}  // namespace

bool ShadowPolygon::Contains(const Eigen::Vector2d& p) const {
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector2d a = points[i], b = points[(i + 1) % points.size()];
    const Eigen::Vector2d e = b - a, d = p - a;
    if (e.x() * d.y() - e.y() * d.x() < 0.0) return false;
  }
  return points.size() >= 3;
}

std::shared_ptr<Texture> Texture::FromImage(const cv::Mat& base, double metres_per_texel) {
  if (base.type() != CV_32FC3 || base.empty()) throw std::invalid_argument("Texture: CV_32FC3 image expected");
  auto t = std::make_shared<Texture>();
  t->metres_per_texel = metres_per_texel;
  t->levels.push_back(base.clone());
  while (t->levels.back().cols >= 4 && t->levels.back().rows >= 4) {
    const cv::Mat& prev = t->levels.back();
    cv::Mat next;
    cv::resize(prev, next, cv::Size(prev.cols / 2, prev.rows / 2), 0, 0, cv::INTER_AREA);
    t->levels.push_back(next);
  }
  return t;
}

size_t Scene::AddBox(const Eigen::Vector3d& base_centre, double yaw, const Eigen::Vector3d& size, const Rgb& albedo) {
  const Eigen::Vector3d ex(std::cos(yaw), std::sin(yaw), 0.0), ey(-std::sin(yaw), std::cos(yaw), 0.0), ez(0, 0, 1);
  const Eigen::Vector3d c = base_centre + 0.5 * size.z() * ez;
  const Eigen::Vector3d hx = 0.5 * size.x() * ex, hy = 0.5 * size.y() * ey, hz = 0.5 * size.z() * ez;
  const size_t first = surfaces.size();
  auto face = [&](const Eigen::Vector3d& centre, const Eigen::Vector3d& a, double la, const Eigen::Vector3d& b, double lb) {
    Surface s;
    s.a = a, s.b = b, s.length_a = la, s.length_b = lb;
    s.origin = centre - 0.5 * la * a - 0.5 * lb * b;
    s.albedo = albedo;
    surfaces.push_back(s);
  };
  // Each face's a x b points outwards.
  face(c - hx, -ey, size.y(), ez, size.z());  // -x
  face(c + hx, ey, size.y(), ez, size.z());   // +x
  face(c - hy, ex, size.x(), ez, size.z());   // -y
  face(c + hy, -ex, size.x(), ez, size.z());  // +y
  face(c - hz, ey, size.y(), ex, size.x());   // -z
  face(c + hz, ex, size.x(), ey, size.y());   // +z
  return first;
}

Rasteriser::Rasteriser(const CameraSpec& camera) : lens_(camera), w_(camera.width), h_(camera.height) {
  grid_.resize(static_cast<size_t>(w_ + 1) * (h_ + 1));
  for (int j = 0; j <= h_; ++j) {
    for (int i = 0; i <= w_; ++i) {
      Eigen::Vector2d xy;
      if (!lens_.Undistort(Eigen::Vector2d(i - 0.5, j - 0.5), &xy)) {
        throw std::invalid_argument("Rasteriser: the lens cannot be inverted at pixel corner " + std::to_string(i) + "," +
                                    std::to_string(j));
      }
      grid_[static_cast<size_t>(j) * (w_ + 1) + i] = xy;
    }
  }
}

std::vector<Eigen::Vector2d> Rasteriser::SubpixelOffsets() {
  std::vector<Eigen::Vector2d> out;
  for (int k = 0; k < kSuperSamples; ++k) {
    out.emplace_back((k + 0.5) / kSuperSamples - 0.5, std::fmod((k * kLatticeStep + 0.5) / kSuperSamples, 1.0) - 0.5);
  }
  return out;
}

Eigen::Vector2d Rasteriser::RayAt(double u, double v) const {
  const double gx = std::clamp(u + 0.5, 0.0, static_cast<double>(w_)), gy = std::clamp(v + 0.5, 0.0, static_cast<double>(h_));
  const int i = std::min(static_cast<int>(gx), w_ - 1), j = std::min(static_cast<int>(gy), h_ - 1);
  const double ax = gx - i, ay = gy - j;
  const size_t row = static_cast<size_t>(w_ + 1);
  const Eigen::Vector2d& a = grid_[j * row + i];
  const Eigen::Vector2d& b = grid_[j * row + i + 1];
  const Eigen::Vector2d& c = grid_[(j + 1) * row + i];
  const Eigen::Vector2d& d = grid_[(j + 1) * row + i + 1];
  return (1 - ay) * ((1 - ax) * a + ax * b) + ay * ((1 - ax) * c + ax * d);
}

Hit Rasteriser::Trace(const Scene& scene, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                      const std::vector<int>* candidates) {
  Hit best;
  best.t = 1e300;
  auto test = [&](int k) {
    const Surface& s = scene.surfaces[k];
    const Eigen::Vector3d n = s.Normal();
    const double denom = n.dot(dir);
    if (std::abs(denom) < 1e-12) return;
    const double t = n.dot(s.origin - origin) / denom;
    if (!(t > 1e-6) || t >= best.t) return;
    const Eigen::Vector3d p = origin + t * dir - s.origin;
    const double a = p.dot(s.a), b = p.dot(s.b);
    if (s.unbounded) {
      if (std::abs(a) > kGroundExtent || std::abs(b) > kGroundExtent) return;
    } else if (a < 0.0 || a >= s.length_a || b < 0.0 || b >= s.length_b) {
      return;
    }
    for (const Rect2& h : s.holes) {
      if (h.Contains(a, b)) return;
    }
    best.surface = k, best.t = t, best.s = a, best.u = b, best.paint = -1;
    for (int i = static_cast<int>(s.paints.size()) - 1; i >= 0; --i) {
      if (s.paints[i].rect.Contains(a, b)) {
        best.paint = i;
        break;
      }
    }
  };
  if (candidates) {
    for (const int k : *candidates) test(k);
  } else {
    for (int k = 0; k < static_cast<int>(scene.surfaces.size()); ++k) test(k);
  }
  if (best.surface < 0) best.t = 0.0;
  return best;
}

cv::Mat Rasteriser::Render(const Scene& scene, const CameraPose& pose, double* supersampled_fraction) const {
  const Eigen::Matrix3d& R = pose.R_world_cam;
  const Eigen::Vector3d& c = pose.position;
  const double pixel_angle = 1.0 / lens_.spec().fx;
  std::vector<Bounds> surface_bounds;
  for (const Surface& s : scene.surfaces) surface_bounds.push_back(ProjectedBounds(s, pose));

  const int tiles_x = (w_ + kTile - 1) / kTile, tiles_y = (h_ + kTile - 1) / kTile;
  std::vector<std::vector<int>> tile_candidates(static_cast<size_t>(tiles_x) * tiles_y);
  const size_t row = static_cast<size_t>(w_ + 1);
  for (int ty = 0; ty < tiles_y; ++ty) {
    for (int tx = 0; tx < tiles_x; ++tx) {
      Bounds tb;
      for (int j = ty * kTile; j <= std::min(h_, (ty + 1) * kTile); ++j) {
        for (int i = tx * kTile; i <= std::min(w_, (tx + 1) * kTile); ++i) tb.Add(grid_[j * row + i]);
      }
      auto& list = tile_candidates[static_cast<size_t>(ty) * tiles_x + tx];
      for (size_t k = 0; k < scene.surfaces.size(); ++k) {
        if (!surface_bounds[k].Empty() && surface_bounds[k].Overlaps(tb)) list.push_back(static_cast<int>(k));
      }
    }
  }
  auto candidates_at = [&](int px, int py) -> const std::vector<int>* {
    const int tx = std::clamp(px / kTile, 0, tiles_x - 1), ty = std::clamp(py / kTile, 0, tiles_y - 1);
    return &tile_candidates[static_cast<size_t>(ty) * tiles_x + tx];
  };
  auto world_dir = [&](const Eigen::Vector2d& xy) { return (R * Eigen::Vector3d(xy.x(), xy.y(), 1.0)).normalized(); };
  auto region = [](const Hit& h) { return h.surface < 0 ? -1 : h.surface * 1024 + h.paint + 1; };

  // The corners' regions, each traced with the candidates of the pixel below-right of it.
  std::vector<int> corner_region(row * (h_ + 1));
  for (int j = 0; j <= h_; ++j) {
    for (int i = 0; i <= w_; ++i) {
      const Hit hit = Trace(scene, c, world_dir(grid_[j * row + i]), candidates_at(std::min(i, w_ - 1), std::min(j, h_ - 1)));
      corner_region[j * row + i] = region(hit);
    }
  }
  cv::Mat out(h_, w_, CV_32FC3);
  size_t supersampled = 0;
  const std::vector<Eigen::Vector2d> offsets = SubpixelOffsets();
  for (int v = 0; v < h_; ++v) {
    cv::Vec3f* dst = out.ptr<cv::Vec3f>(v);
    for (int u = 0; u < w_; ++u) {
      const std::vector<int>* cand = candidates_at(u, v);
      const Eigen::Vector3d d = world_dir(RayAt(u, v));
      const Hit centre = Trace(scene, c, d, cand);
      const int r = region(centre);
      const bool uniform = corner_region[v * row + u] == r && corner_region[v * row + u + 1] == r &&
                           corner_region[(v + 1) * row + u] == r && corner_region[(v + 1) * row + u + 1] == r;
      Rgb sum;
      if (uniform) {
        sum = Shade(scene, centre, d, pixel_angle);
      } else {
        ++supersampled;
        sum.setZero();
        for (const Eigen::Vector2d& o : offsets) {
          const Eigen::Vector3d ds = world_dir(RayAt(u + o.x(), v + o.y()));
          sum += Shade(scene, Trace(scene, c, ds, cand), ds, pixel_angle);
        }
        sum /= static_cast<float>(kSuperSamples);
      }
      dst[u] = cv::Vec3f(sum.x(), sum.y(), sum.z());
    }
  }
  if (supersampled_fraction) *supersampled_fraction = static_cast<double>(supersampled) / (static_cast<double>(w_) * h_);
  return out;
}

}  // namespace imav::imagery
