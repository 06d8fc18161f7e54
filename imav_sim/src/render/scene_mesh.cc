#include "imav_sim/render/scene_mesh.h"

#include <algorithm>
#include <array>

namespace imav::sim {
namespace {

using Eigen::Vector3d;

constexpr double kEps = 1e-6;  // metres: far below any size in the arena, far above rounding

struct Quad {
  std::array<Vector3d, 4> corners;  // counter-clockwise seen from the front
  Vector3d normal, albedo;
};

void AddQuad(const Vector3d& a, const Vector3d& b, const Vector3d& c, const Vector3d& d, const Vector3d& normal,
             const Vector3d& albedo, std::vector<Quad>* quads) {
  quads->push_back({{a, b, c, d}, normal, albedo});
}

// Appends `quads` as triangles: two a quad, or, when corners of `all` lie inside its edges, a fan
// from its centre through its corners and those. Pieces of the surface meet along such edges (a wall's
// foot on the ground, the strips around an opening); with a T-junction there the rasteriser can
// leave a pixel between them uncovered, through which whatever was drawn before would show.
void Emit(const std::vector<Quad>& quads, const std::vector<Quad>& all, Mesh* mesh) {
  auto push = [&](const Vector3d& p, const Quad& q) {
    MeshVertex v{};
    for (int i = 0; i < 3; ++i) {
      v.position[i] = static_cast<float>(p[i]);
      v.normal[i] = static_cast<float>(q.normal[i]);
      v.albedo[i] = static_cast<float>(q.albedo[i]);
    }
    mesh->push_back(v);
  };
  for (const Quad& q : quads) {
    std::vector<Vector3d> boundary;
    for (int e = 0; e < 4; ++e) {
      const Vector3d& a = q.corners[e];
      const Vector3d edge = q.corners[(e + 1) % 4] - a;
      const double length = edge.norm();
      std::vector<std::pair<double, Vector3d>> inner;
      for (const Quad& other : all) {
        for (const Vector3d& p : other.corners) {
          const double t = (p - a).dot(edge) / (length * length);
          if (t * length > kEps && (1 - t) * length > kEps && (a + t * edge - p).norm() < kEps &&
              std::none_of(inner.begin(), inner.end(), [&](const auto& x) { return (x.second - p).norm() < kEps; })) {
            inner.push_back({t, p});
          }
        }
      }
      std::sort(inner.begin(), inner.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
      boundary.push_back(a);
      for (const auto& x : inner) boundary.push_back(x.second);
    }
    if (boundary.size() == 4) {  // no T-junction: two triangles, as few as llvmpipe can set up
      for (int i : {0, 1, 2, 0, 2, 3}) push(boundary[i], q);
      continue;
    }
    const Vector3d centre = (q.corners[0] + q.corners[1] + q.corners[2] + q.corners[3]) / 4;
    for (size_t i = 0; i < boundary.size(); ++i) {
      push(centre, q);
      push(boundary[i], q);
      push(boundary[(i + 1) % boundary.size()], q);
    }
  }
}

struct Face {
  std::array<Vector3d, 4> corners;  // counter-clockwise seen from outside the box
  Vector3d normal;
};

// The six faces of a box, each wound counter-clockwise seen from outside.
std::array<Face, 6> BoxFaces(const Vector3d& lo, const Vector3d& hi) {
  auto p = [&](int x, int y, int z) { return Vector3d(x ? hi.x() : lo.x(), y ? hi.y() : lo.y(), z ? hi.z() : lo.z()); };
  return {{
      {{p(0, 0, 0), p(0, 0, 1), p(0, 1, 1), p(0, 1, 0)}, -Vector3d::UnitX()},
      {{p(1, 0, 0), p(1, 1, 0), p(1, 1, 1), p(1, 0, 1)}, Vector3d::UnitX()},
      {{p(0, 0, 0), p(1, 0, 0), p(1, 0, 1), p(0, 0, 1)}, -Vector3d::UnitY()},
      {{p(0, 1, 0), p(0, 1, 1), p(1, 1, 1), p(1, 1, 0)}, Vector3d::UnitY()},
      {{p(0, 0, 0), p(0, 1, 0), p(1, 1, 0), p(1, 0, 0)}, -Vector3d::UnitZ()},
      {{p(0, 0, 1), p(1, 0, 1), p(1, 1, 1), p(0, 1, 1)}, Vector3d::UnitZ()},
  }};
}

bool InsideOpen(const Vector3d& p, const Vector3d& lo, const Vector3d& hi) {
  return (p.array() > lo.array()).all() && (p.array() < hi.array()).all();
}

// A rectangle on an axis-aligned plane, in the plane's two other axes (axis + 1, axis + 2 mod 3).
struct Rect {
  double lo[2], hi[2];
};

// `r` minus `cut`, as up to four rectangles appended to `out`.
void Subtract(const Rect& r, const Rect& cut, std::vector<Rect>* out) {
  const bool apart = cut.lo[0] >= r.hi[0] - kEps || cut.hi[0] <= r.lo[0] + kEps || cut.lo[1] >= r.hi[1] - kEps ||
                     cut.hi[1] <= r.lo[1] + kEps;
  if (apart) {
    out->push_back(r);
    return;
  }
  if (cut.lo[0] > r.lo[0] + kEps) out->push_back({{r.lo[0], r.lo[1]}, {cut.lo[0], r.hi[1]}});
  if (cut.hi[0] < r.hi[0] - kEps) out->push_back({{cut.hi[0], r.lo[1]}, {r.hi[0], r.hi[1]}});
  const double a = std::max(r.lo[0], cut.lo[0]), b = std::min(r.hi[0], cut.hi[0]);
  if (cut.lo[1] > r.lo[1] + kEps) out->push_back({{a, r.lo[1]}, {b, cut.lo[1]}});
  if (cut.hi[1] < r.hi[1] - kEps) out->push_back({{a, cut.hi[1]}, {b, r.hi[1]}});
}

// Where a piece of the house's surface lies, which fixes its place in the drawing order.
enum class Part { kCavity, kReveal, kHull };

}  // namespace

StaticScene StaticSceneMesh(const Arena& arena) {
  std::vector<Quad> ground, floor_cell;
  // Ground as a 3x3 grid around the house footprint, so its cells share whole edges (no cracks).
  const Vector3d up = Vector3d::UnitZ();
  const double gx0 = arena.ground_centre.x() - arena.ground_size.x() / 2;
  const double gx1 = arena.ground_centre.x() + arena.ground_size.x() / 2;
  const double gy0 = arena.ground_centre.y() - arena.ground_size.y() / 2;
  const double gy1 = arena.ground_centre.y() + arena.ground_size.y() / 2;
  const Box& h = arena.house;
  const std::array<double, 4> xs = {gx0, std::clamp(h.min.x(), gx0, gx1), std::clamp(h.max.x(), gx0, gx1), gx1};
  const std::array<double, 4> ys = {gy0, std::clamp(h.min.y(), gy0, gy1), std::clamp(h.max.y(), gy0, gy1), gy1};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      if (xs[i + 1] - xs[i] < kEps || ys[j + 1] - ys[j] < kEps) continue;
      const bool floor = i == 1 && j == 1;
      AddQuad({xs[i], ys[j], 0}, {xs[i + 1], ys[j], 0}, {xs[i + 1], ys[j + 1], 0}, {xs[i], ys[j + 1], 0}, up,
              floor ? arena.interior_colour : arena.ground_colour, floor ? &floor_cell : &ground);
    }
  }

  // The surface of the union of the solids: every box face minus what other solids cover just in
  // front of it, sorted by part. The hull is a box and the cavity convex, so no two front-facing
  // pieces of one part overlap on screen; a reveal (inside an opening) can only hide the cavity, and
  // the hull can hide both but nothing can hide it. Faces on the ground face down and are left out.
  const double t = arena.wall_thickness;
  const Vector3d cavity_lo(h.min.x() + t, h.min.y() + t, h.min.z());
  const Vector3d cavity_hi = h.max.array() - t;
  std::array<std::vector<Quad>, 3> parts;
  for (size_t s = 0; s < arena.solids.size(); ++s) {
    const Box& box = arena.solids[s];
    for (int axis = 0; axis < 3; ++axis) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      for (const double side : {-1.0, 1.0}) {
        const double plane = side > 0 ? box.max[axis] : box.min[axis];
        const double front = plane + side * kEps;
        if (axis == 2 && front < 0.0) continue;
        std::vector<Rect> pieces = {{{box.min[u], box.min[v]}, {box.max[u], box.max[v]}}};
        for (size_t o = 0; o < arena.solids.size() && !pieces.empty(); ++o) {
          const Box& other = arena.solids[o];
          if (o == s || !(other.min[axis] < front && front < other.max[axis])) continue;
          std::vector<Rect> left;
          for (const Rect& r : pieces) Subtract(r, {{other.min[u], other.min[v]}, {other.max[u], other.max[v]}}, &left);
          pieces.swap(left);
        }
        Vector3d normal = Vector3d::Zero();
        normal[axis] = side;
        for (const Rect& r : pieces) {
          auto corner = [&](int i, int j) {
            Vector3d c;
            c[axis] = plane;
            c[u] = i ? r.hi[0] : r.lo[0];
            c[v] = j ? r.hi[1] : r.lo[1];
            return c;
          };
          const Vector3d centre = (corner(0, 0) + corner(1, 1)) / 2 + kEps * normal;
          const Part part = InsideOpen(centre, cavity_lo, cavity_hi) ? Part::kCavity
                            : InsideOpen(centre, h.min, h.max)       ? Part::kReveal
                                                                     : Part::kHull;
          const Vector3d& albedo = part == Part::kHull ? arena.wall_colour : arena.interior_colour;
          std::vector<Quad>* out = &parts[static_cast<size_t>(part)];
          // (u, v, axis) is right-handed: u, v counter-clockwise seen from +axis.
          if (side > 0) {
            AddQuad(corner(0, 0), corner(1, 0), corner(1, 1), corner(0, 1), normal, albedo, out);
          } else {
            AddQuad(corner(0, 0), corner(0, 1), corner(1, 1), corner(1, 0), normal, albedo, out);
          }
        }
      }
    }
  }
  std::vector<Quad> all = ground;
  for (const auto* group : {&floor_cell, &parts[0], &parts[1], &parts[2]}) all.insert(all.end(), group->begin(), group->end());
  StaticScene scene;
  for (const Quad& cell : ground) {
    const size_t begin = scene.vertices.size();
    Emit({cell}, all, &scene.vertices);
    scene.ground.push_back({cell.corners[0].head<2>(), cell.corners[2].head<2>(), begin, scene.vertices.size()});
  }
  scene.interior_begin = scene.vertices.size();
  Emit(floor_cell, all, &scene.vertices);
  for (const Part part : {Part::kCavity, Part::kReveal}) Emit(parts[static_cast<size_t>(part)], all, &scene.vertices);
  scene.interior_end = scene.vertices.size();
  Emit(parts[static_cast<size_t>(Part::kHull)], all, &scene.vertices);
  return scene;
}

std::vector<FrameVertex> FrameRingMesh(const Arena& arena, const std::array<double, 2>& margins) {
  std::vector<FrameVertex> mesh;
  const double x = arena.FacadeX();
  const auto landmarks = arena.Landmarks();
  for (size_t k = 0; k < landmarks.size(); ++k) {
    const Landmark& lm = *landmarks[k];
    const FacadeRect& o = lm.opening;
    const FacadeRect outer{lm.outer_corners[kTopRight].y(), lm.outer_corners[kTopLeft].y(),
                           lm.outer_corners[kBottomLeft].z(), lm.outer_corners[kTopLeft].z()};
    const double m = std::clamp(margins[k], 0.0, 0.45 * std::min(o.y1 - o.y0, o.z1 - o.z0));
    const bool has_bottom = outer.z0 < o.z0;
    // Left and right strips span the whole height; top and bottom strips fill between them.
    std::vector<FacadeRect> quads = {{o.y1 - m, outer.y1 + m, outer.z0 - m, outer.z1 + m},
                                     {outer.y0 - m, o.y0 + m, outer.z0 - m, outer.z1 + m},
                                     {o.y0 + m, o.y1 - m, o.z1 - m, outer.z1 + m}};
    if (has_bottom) quads.push_back({o.y0 + m, o.y1 - m, outer.z0 - m, o.z0 + m});
    const std::array<float, 4> outer_f = {float(outer.y0), float(outer.y1), float(outer.z0), float(outer.z1)};
    const std::array<float, 4> opening_f = {float(o.y0), float(o.y1), float(o.z0), float(o.z1)};
    for (const FacadeRect& r : quads) {
      // Seen from -x, counter-clockwise runs towards -y along the bottom edge.
      const std::array<std::array<double, 2>, 4> corners = {{{r.y1, r.z0}, {r.y0, r.z0}, {r.y0, r.z1}, {r.y1, r.z1}}};
      for (int c : {0, 1, 2, 0, 2, 3}) {
        FrameVertex v{};
        v.position[0] = float(x), v.position[1] = float(corners[c][0]), v.position[2] = float(corners[c][1]);
        for (int i = 0; i < 3; ++i) v.albedo[i] = float(lm.colour[i]);
        std::copy(outer_f.begin(), outer_f.end(), v.outer);
        std::copy(opening_f.begin(), opening_f.end(), v.opening);
        mesh.push_back(v);
      }
    }
  }
  return mesh;
}

Mesh DistractorMesh(const std::vector<Distractor>& distractors) {
  std::vector<Quad> quads;
  for (const Distractor& d : distractors) {
    for (const Face& face : BoxFaces(d.min, d.max)) {
      AddQuad(face.corners[0], face.corners[1], face.corners[2], face.corners[3], face.normal, d.colour, &quads);
    }
  }
  Mesh mesh;
  Emit(quads, {}, &mesh);
  return mesh;
}

}  // namespace imav::sim
