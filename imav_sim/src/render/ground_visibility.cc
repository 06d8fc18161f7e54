#include "imav_sim/render/ground_visibility.h"

#include <algorithm>
#include <vector>

namespace imav::sim {
namespace {

using Eigen::Vector3d;

constexpr double kShrink = 0.01;     // metres: the hull's margin (0.1 px at 60 m)
constexpr double kViewMargin = 2.0;  // pixels beyond the view's outer pixel centres

// A half-space n . p + d >= 0.
struct HalfSpace {
  Vector3d n;
  double d;
};

// `polygon` (convex, in order) cut by `h` (Sutherland-Hodgman).
std::vector<Vector3d> Clip(const std::vector<Vector3d>& polygon, const HalfSpace& h) {
  std::vector<Vector3d> out;
  for (size_t i = 0; i < polygon.size(); ++i) {
    const Vector3d& a = polygon[i];
    const Vector3d& b = polygon[(i + 1) % polygon.size()];
    const double da = h.n.dot(a) + h.d, db = h.n.dot(b) + h.d;
    if (da >= 0) out.push_back(a);
    if ((da >= 0) != (db >= 0)) out.push_back(a + (b - a) * (da / (da - db)));
  }
  return out;
}

// Whether the segment from `from` to `to` meets the box [lo, hi] (slab test).
bool SegmentMeetsBox(const Vector3d& from, const Vector3d& to, const Vector3d& lo, const Vector3d& hi) {
  double t0 = 0.0, t1 = 1.0;
  const Vector3d dir = to - from;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(dir[i]) < 1e-12) {
      if (from[i] < lo[i] || from[i] > hi[i]) return false;
      continue;
    }
    double a = (lo[i] - from[i]) / dir[i], b = (hi[i] - from[i]) / dir[i];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a), t1 = std::min(t1, b);
    if (t0 > t1) return false;
  }
  return true;
}

}  // namespace

bool GroundCellHidden(const Box& hull, const PinholeView& view, const Eigen::Isometry3d& optical_in_world, double near,
                      const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  // The cell in the optical frame, cut to what the view can show: in front of the near plane (at
  // half its distance, to be generous) and within the view's pixels plus a margin.
  const Eigen::Isometry3d world_to_optical = optical_in_world.inverse(Eigen::Isometry);
  std::vector<Vector3d> cell;
  for (const Eigen::Vector2d& c : {lo, Eigen::Vector2d(hi.x(), lo.y()), hi, Eigen::Vector2d(lo.x(), hi.y())}) {
    cell.push_back(world_to_optical * Vector3d(c.x(), c.y(), 0.0));
  }
  const double u0 = -kViewMargin, u1 = view.width - 1 + kViewMargin;
  const double v0 = -kViewMargin, v1 = view.height - 1 + kViewMargin;
  // u = fx x / z + cx >= u0  <=>  fx x - (u0 - cx) z >= 0 for z > 0, and alike for the others.
  const HalfSpace planes[] = {
      {Vector3d::UnitZ(), -0.5 * near},
      {Vector3d(view.fx, 0, -(u0 - view.cx)), 0},
      {Vector3d(-view.fx, 0, u1 - view.cx), 0},
      {Vector3d(0, view.fy, -(v0 - view.cy)), 0},
      {Vector3d(0, -view.fy, v1 - view.cy), 0},
  };
  for (const HalfSpace& h : planes) {
    cell = Clip(cell, h);
    if (cell.empty()) return true;  // out of view
  }
  // The points whose sight line crosses the (convex) hull form a convex set, so the cell's visible
  // part, the convex hull of its clipped corners, is hidden if they all are.
  const Vector3d camera = optical_in_world.translation();
  const Vector3d box_lo = hull.min.array() + kShrink, box_hi = hull.max.array() - kShrink;
  return std::all_of(cell.begin(), cell.end(), [&](const Vector3d& p) {
    return SegmentMeetsBox(camera, optical_in_world * p, box_lo, box_hi);
  });
}

}  // namespace imav::sim
