// What the rasteriser draws: flat rectangles in the world (walls, the ground, boxes made of six of
// them), each with a reflectance (flat or a texture), painted rectangles on it and holes through it,
// lit by an ambient term and a sun, in front of a background. Radiance is linear (before the
// camera's white balance and tone curve: post.h).
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

namespace imav::imagery {

using Rgb = Eigen::Vector3f;

// A reflectance image with its mip levels (CV_32FC3, linear reflectance 0-1), `metres_per_texel`
// at level 0; texel (i, j) covers [i, i+1) x [j, j+1) in units of that size. Wraps around.
struct Texture {
  std::vector<cv::Mat> levels;
  double metres_per_texel = 0.01;
  // Builds the mip levels from `base`.
  static std::shared_ptr<Texture> FromImage(const cv::Mat& base, double metres_per_texel);
};

// An axis-aligned rectangle in a surface's (s, t) coordinates (metres).
struct Rect2 {
  double s0 = 0, s1 = 0, t0 = 0, t1 = 0;
  bool Contains(double s, double t) const { return s >= s0 && s < s1 && t >= t0 && t < t1; }
};

struct Paint {
  Rect2 rect;
  Rgb albedo{0, 0, 0};
  float texture_mix = 0.0f;  // how much of the surface's texture shows through the paint (0-1)
};

// A convex polygon in (s, t) where the sun does not reach (a shadow cast on the surface).
struct ShadowPolygon {
  std::vector<Eigen::Vector2d> points;  // counter-clockwise in (s, t)
  bool Contains(const Eigen::Vector2d& p) const;
};

// Points origin + s a + t b with s in [0, length_a), t in [0, length_b); a and b orthonormal.
struct Surface {
  Eigen::Vector3d origin{0, 0, 0}, a{1, 0, 0}, b{0, 1, 0};
  double length_a = 1, length_b = 1;
  bool unbounded = false;  // the ground: the whole plane (within 500 m)
  Rgb albedo{0.5f, 0.5f, 0.5f};
  std::shared_ptr<const Texture> texture;  // replaces `albedo` when set
  Eigen::Vector2d texture_offset{0, 0};    // metres added to (s, t) before the lookup
  std::vector<Paint> paints;               // later ones over earlier ones
  std::vector<Rect2> holes;                // rays pass through
  std::vector<ShadowPolygon> shadows;
  float light = 1.0f;  // scales the light it receives (the inside of the house is dim)
  Eigen::Vector3d Normal() const { return a.cross(b); }
};

struct Lighting {
  Rgb ambient{0.6f, 0.6f, 0.6f};  // irradiance from every direction (grey sky or a hall's lamps)
  Rgb sun{0.0f, 0.0f, 0.0f};      // a directional light, times max(0, n . towards_sun)
  Eigen::Vector3d towards_sun{0, 0, 1};
};

// Radiance of rays that hit nothing: `horizon` at and below the horizon, blending to `zenith` above.
struct Background {
  Rgb horizon{0.8f, 0.8f, 0.8f}, zenith{0.6f, 0.7f, 0.9f};
};

struct Scene {
  std::vector<Surface> surfaces;
  Lighting lighting;
  Background background;

  // A box (six faces, facing outwards) with its base centred at `base_centre`, turned by `yaw`
  // (radians about +z); size along its own x, y and z. Returns the index of its first face; the
  // faces are -x, +x, -y, +y, -z, +z in that order.
  size_t AddBox(const Eigen::Vector3d& base_centre, double yaw, const Eigen::Vector3d& size, const Rgb& albedo);
};

}  // namespace imav::imagery
