#include "imav_sim/render/view_regions.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace imav::sim {
namespace {

using Eigen::Vector3d;

constexpr double kShrink = 0.01;     // metres every surface is taken smaller by: 0.1 px at 60 m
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

// The rows whose every pixel's ray satisfies `sees`, when the rays that do form a convex set: a
// row does if its two ends, a pixel beyond the view on each side, do, and such rows are
// consecutive. Rows -1 and height, beyond the view, are tested too, so that a row of margin is
// left out at each end of the span.
template <typename Sees>
RowSpan RowsWhere(const PinholeView& view, const Eigen::Isometry3d& optical_in_world, const Sees& sees) {
  const Eigen::Matrix3d rotation = optical_in_world.linear();
  std::vector<bool> inside(static_cast<size_t>(view.height) + 2);  // rows -1 .. height
  for (int row = -1; row <= view.height; ++row) {
    const double v = view.height - 1 - row;  // GL window row to pinhole pixel row
    auto ray = [&](double u) { return Vector3d(rotation * Vector3d((u - view.cx) / view.fx, (v - view.cy) / view.fy, 1.0)); };
    inside[static_cast<size_t>(row + 1)] = sees(ray(-1.0)) && sees(ray(view.width));
  }
  const auto first = std::find(inside.begin(), inside.end(), true);
  if (first == inside.end()) return {};
  const auto last = std::find(first, inside.end(), false);
  // Back to rows (index - 1), one in from each end, within the view.
  const RowSpan span{std::max(static_cast<int>(first - inside.begin()), 0),
                     std::min(static_cast<int>(last - inside.begin()) - 2, view.height)};
  if (span.last <= span.first) return {};
  return span;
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

RowSpan GroundRows(const PinholeView& view, const Eigen::Isometry3d& optical_in_world, double near,
                   const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  const Vector3d camera = optical_in_world.translation();
  const Eigen::Vector2d inner_lo = lo.array() + kShrink, inner_hi = hi.array() - kShrink;
  // A ray of depth 1 in the optical frame reaches z = 0 at depth t.
  return RowsWhere(view, optical_in_world, [&](const Vector3d& ray) {
    if (ray.z() >= 0) return false;
    const double t = -camera.z() / ray.z();
    const Eigen::Vector2d hit = (camera + t * ray).head<2>();
    return t >= 2 * near && (hit.array() >= inner_lo.array()).all() && (hit.array() <= inner_hi.array()).all();
  });
}

RowSpan FacadeRows(const Arena& arena, const PinholeView& view, const Eigen::Isometry3d& optical_in_world, double near) {
  const Vector3d camera = optical_in_world.translation();
  const double x = arena.FacadeX();
  const Box& h = arena.house;
  if (camera.x() >= x) return {};
  return RowsWhere(view, optical_in_world, [&](const Vector3d& ray) {
    if (ray.x() <= 0) return false;
    const double t = (x - camera.x()) / ray.x();
    const Vector3d hit = camera + t * ray;
    return t >= 2 * near && hit.y() > h.min.y() + kShrink && hit.y() < h.max.y() - kShrink &&
           hit.z() > h.min.z() + kShrink && hit.z() < h.max.z() - kShrink;
  });
}

std::optional<std::vector<PixelRect>> FrameBoxes(const Arena& arena, const PinholeView& view,
                                                 const Eigen::Isometry3d& optical_in_world, double near,
                                                 const std::array<double, 2>& margins) {
  const Eigen::Isometry3d world_to_optical = optical_in_world.inverse(Eigen::Isometry);
  const double x = arena.FacadeX();
  std::vector<PixelRect> boxes;
  const auto landmarks = arena.Landmarks();
  for (size_t k = 0; k < landmarks.size(); ++k) {
    const Landmark& lm = *landmarks[k];
    const double m = std::max(margins[k], 0.0);
    const double y0 = lm.outer_corners[kTopRight].y() - m, y1 = lm.outer_corners[kTopLeft].y() + m;
    const double z0 = lm.outer_corners[kBottomLeft].z() - m, z1 = lm.outer_corners[kTopLeft].z() + m;
    double lo_x = 1e300, hi_x = -1e300, lo_y = 1e300, hi_y = -1e300;
    for (const double y : {y0, y1}) {
      for (const double z : {z0, z1}) {
        const Vector3d c = world_to_optical * Vector3d(x, y, z);
        if (c.z() <= near) return std::nullopt;
        // GL window coordinates: x = u + 0.5, y from the bottom = height - 0.5 - v.
        const double wx = view.fx * c.x() / c.z() + view.cx + 0.5;
        const double wy = view.height - 0.5 - (view.fy * c.y() / c.z() + view.cy);
        lo_x = std::min(lo_x, wx), hi_x = std::max(hi_x, wx), lo_y = std::min(lo_y, wy), hi_y = std::max(hi_y, wy);
      }
    }
    // Fragments are the pixels whose centres the frame covers; two pixels to spare.
    PixelRect box{static_cast<int>(std::clamp(std::floor(lo_x) - 2, 0.0, double(view.width))),
                  static_cast<int>(std::clamp(std::floor(lo_y) - 2, 0.0, double(view.height))),
                  static_cast<int>(std::clamp(std::ceil(hi_x) + 2, 0.0, double(view.width))),
                  static_cast<int>(std::clamp(std::ceil(hi_y) + 2, 0.0, double(view.height)))};
    if (box.x1 <= box.x0 || box.y1 <= box.y0) continue;  // out of view
    // Merged with every box it overlaps, until it overlaps none.
    for (bool merged = true; merged;) {
      merged = false;
      for (auto other = boxes.begin(); other != boxes.end(); ++other) {
        if (other->x0 < box.x1 && box.x0 < other->x1 && other->y0 < box.y1 && box.y0 < other->y1) {
          box = {std::min(box.x0, other->x0), std::min(box.y0, other->y0), std::max(box.x1, other->x1),
                 std::max(box.y1, other->y1)};
          boxes.erase(other);
          merged = true;
          break;
        }
      }
    }
    boxes.push_back(box);
  }
  return boxes;
}

}  // namespace imav::sim
