// A supersampled CPU ray caster for Scene: for every pixel, the rays of its four corners and its
// centre; a pixel whose five rays see the same surface and paint is shaded from its centre (the
// texture read at the pixel's footprint, from its mip levels), any other pixel is the mean of 55
// rays on a Fibonacci lattice over its square (a box filter: an edge's half-way crossing is where
// the edge is). Rays come from the lens's inverse mapping (lens.h). Shares no code with imav_sim.
#pragma once

#include <opencv2/core.hpp>

#include "imav_imagery/lens.h"
#include "imav_imagery/scene.h"

namespace imav::imagery {

struct Hit {
  int surface = -1;  // -1: the background
  int paint = -1;    // index into the surface's paints, -1 for its bare reflectance
  double t = 0;      // distance along the (unit) ray
  double s = 0, u = 0;  // the surface's (s, t) coordinates of the hit
};

class Rasteriser {
 public:
  explicit Rasteriser(const CameraSpec& camera);
  const Lens& lens() const { return lens_; }

  // Linear radiance (CV_32FC3: R, G, B), the camera's size. `supersampled_fraction`, when given,
  // receives the fraction of pixels that were supersampled.
  cv::Mat Render(const Scene& scene, const CameraPose& pose, double* supersampled_fraction = nullptr) const;

  // The nearest surface along origin + t dir (dir of unit length), t > 1e-6; holes let it through.
  static Hit Trace(const Scene& scene, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                   const std::vector<int>* candidates = nullptr);

  // The normalised undistorted coordinates of pixel position (u, v), from the corner grid
  // (bilinear; within 1e-3 px of the exact inverse: a test checks it).
  Eigen::Vector2d RayAt(double u, double v) const;

  // The supersampled pixels' ray offsets from the pixel centre, in [-0.5, 0.5)^2.
  static std::vector<Eigen::Vector2d> SubpixelOffsets();

 private:
  Lens lens_;
  int w_, h_;
  std::vector<Eigen::Vector2d> grid_;  // (w + 1) x (h + 1) pixel corners: normalised coordinates
};

}  // namespace imav::imagery
