#include "imav_imagery/generator.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <random>

#include "imav_imagery/textures.h"

namespace imav::imagery {
namespace {

constexpr double kDeg = M_PI / 180.0;

struct Rng {
  std::mt19937_64 g;
  explicit Rng(uint64_t seed) : g(seed * 0x2545F4914F6CDD1DULL + 0x9E3779B97F4A7C15ULL) {}
  double U(double a, double b) { return std::uniform_real_distribution<double>(a, b)(g); }
  bool B(double p) { return U(0.0, 1.0) < p; }
  int I(int a, int b) { return std::uniform_int_distribution<int>(a, b)(g); }
};

std::array<double, 3> Hsv(double h, double s, double v) { return {h, s, v}; }

Rgb FromHsv(const std::array<double, 3>& hsv) { return LinearFromHsv(hsv[0], hsv[1], hsv[2]); }

std::array<double, 3> PaintHsv(Rng* rng, bool red, const ConditionRanges& r) {
  if (red) return Hsv(rng->U(r.red_hue_min, r.red_hue_max), rng->U(r.red_sat_min, 1.0), rng->U(r.red_val_min, r.red_val_max));
  return Hsv(rng->U(r.blue_hue_min, r.blue_hue_max), rng->U(r.blue_sat_min, 1.0), rng->U(r.blue_val_min, r.blue_val_max));
}

// A colour that is neither paint: yellow to cyan (55-185 deg), magenta (295-305 deg), or achromatic.
std::array<double, 3> OtherHsv(Rng* rng) {
  const double pick = rng->U(0, 1);
  if (pick < 0.6) return Hsv(rng->U(55, 185), rng->U(0.4, 1.0), rng->U(0.3, 0.95));
  if (pick < 0.7) return Hsv(rng->U(295, 305), rng->U(0.4, 1.0), rng->U(0.3, 0.95));
  return Hsv(rng->U(0, 360), rng->U(0, 0.1), rng->U(0.05, 0.95));
}

std::array<double, 3> NeutralHsv(Rng* rng, double vmin, double vmax) { return Hsv(rng->U(0, 360), rng->U(0, 0.12), rng->U(vmin, vmax)); }

struct Rect3 {  // a rectangle on the façade: y from y0 to y1, z from z0 to z1
  double y0, y1, z0, z1;
  bool Overlaps(const Rect3& o, double margin) const {
    return y0 - margin < o.y1 && o.y0 - margin < y1 && z0 - margin < o.z1 && o.z0 - margin < z1;
  }
};

Rect3 OuterRect(const FrameSpec& f) { return {f.outer[1].y(), f.outer[0].y(), f.outer[2].z(), f.outer[0].z()}; }

// Everything the scene's builders share.
struct Builder {
  const ArenaSpec& arena;
  const ConditionRanges& ranges;
  Rng* rng;
  Scene scene;
  Conditions* cond;
  int facade = -1;
  std::vector<Rect3> used;  // façade rectangles taken (frames, posters)

  Rect2 FacadeRect(const Rect3& r) const { return {arena.house_y1 - r.y1, arena.house_y1 - r.y0, r.z0, r.z1}; }

  void PaintOnFacade(const Rect3& r, const Rgb& albedo, float mix) {
    scene.surfaces[facade].paints.push_back({FacadeRect(r), albedo, mix});
  }

  // The bars of a frame around the opening [y0, y1] x [z0, z1].
  void PaintFrame(double y0, double y1, double z0, double z1, double bar, bool left, bool top, bool right, bool bottom,
                  const Rgb& albedo, float mix) {
    const double yl = y1 + (left ? bar : 0), yr = y0 - (right ? bar : 0), zt = z1 + (top ? bar : 0), zb = z0 - (bottom ? bar : 0);
    if (left) PaintOnFacade({y1, yl, zb, zt}, albedo, mix);
    if (right) PaintOnFacade({yr, y0, zb, zt}, albedo, mix);
    if (top) PaintOnFacade({yr, yl, z1, zt}, albedo, mix);
    if (bottom) PaintOnFacade({yr, yl, zb, z0}, albedo, mix);
  }

  void AddQuad(const Eigen::Vector3d& origin, const Eigen::Vector3d& a, double la, const Eigen::Vector3d& b, double lb,
               const Rgb& albedo, std::shared_ptr<const Texture> tex, float light) {
    Surface s;
    s.origin = origin, s.a = a, s.b = b, s.length_a = la, s.length_b = lb;
    s.albedo = albedo, s.texture = std::move(tex), s.light = light;
    scene.surfaces.push_back(s);
  }

  // A free rectangle of the given size on the façade, clear of what is there; false when none found.
  bool FreeFacadeSpot(double w, double h, double zmin, Rect3* out) {
    for (int tries = 0; tries < 30; ++tries) {
      const double y0 = rng->U(arena.house_y0 + 0.05, arena.house_y1 - 0.05 - w);
      const double z0 = rng->U(zmin, arena.house_height - 0.05 - h);
      const Rect3 r{y0, y0 + w, z0, z0 + h};
      bool free = true;
      for (const Rect3& u : used) free &= !r.Overlaps(u, 0.3);
      if (free) {
        *out = r;
        used.push_back(r);
        return true;
      }
    }
    return false;
  }
};

void BuildHouse(Builder* b, bool paint_frames) {
  const ArenaSpec& a = b->arena;
  Rng& rng = *b->rng;
  Conditions& cond = *b->cond;
  // The façade: s to the right as seen from outside (-y), t up.
  const auto wall_hsv = Hsv(rng.U(0, 360), rng.U(0, b->ranges.wall_sat_max), rng.U(b->ranges.wall_val_min, b->ranges.wall_val_max));
  cond.wall_hsv = wall_hsv;
  const Rgb wall = FromHsv(wall_hsv);
  const auto wall_kind = static_cast<WallTexture>(rng.I(0, static_cast<int>(WallTexture::kCount) - 1));
  cond.wall_texture = Name(wall_kind);
  const double width = a.house_y1 - a.house_y0, depth = a.house_x1 - a.facade_x;
  auto wall_tex = MakeWallTexture(wall_kind, wall, rng.U(0.03, 0.15), width + 2 * depth, a.house_height, 0.01, &rng.g);
  b->AddQuad({a.facade_x, a.house_y1, 0}, {0, -1, 0}, width, {0, 0, 1}, a.house_height, wall, wall_tex, 1.0f);
  b->facade = static_cast<int>(b->scene.surfaces.size()) - 1;
  Surface& facade = b->scene.surfaces[b->facade];
  facade.texture_offset = {depth, 0.0};
  // Side walls and the roof (the side walls continue the façade's texture round the corners).
  b->AddQuad({a.facade_x, a.house_y0, 0}, {1, 0, 0}, depth, {0, 0, 1}, a.house_height, wall, wall_tex, 1.0f);
  b->scene.surfaces.back().texture_offset = {depth + width, 0.0};
  b->AddQuad({a.house_x1, a.house_y1, 0}, {-1, 0, 0}, depth, {0, 0, 1}, a.house_height, wall, wall_tex, 1.0f);
  b->AddQuad({a.facade_x, a.house_y0, a.house_height}, {1, 0, 0}, depth, {0, 1, 0}, width, 0.8f * wall, nullptr, 1.0f);
  // The inside: dim, dark, a little texture, a few boxes.
  const auto in_hsv = NeutralHsv(&rng, 0.08, 0.45);
  const Rgb inside = FromHsv(in_hsv);
  const float in_light = static_cast<float>(rng.U(0.15, 0.6));
  auto in_tex = MakeWallTexture(WallTexture::kPlaster, inside, 0.2, 8.0, 4.0, 0.02, &rng.g);
  const double t = a.wall_thickness, x0 = a.facade_x + t;
  b->AddQuad({a.house_x1 - 0.01, a.house_y0, 0}, {0, 1, 0}, width, {0, 0, 1}, a.house_height, inside, in_tex, in_light);
  b->AddQuad({x0, a.house_y0 + t, 0}, {1, 0, 0}, depth, {0, 0, 1}, a.house_height, inside, in_tex, in_light);
  b->AddQuad({x0, a.house_y1 - t, 0}, {1, 0, 0}, depth, {0, 0, 1}, a.house_height, inside, in_tex, in_light);
  b->AddQuad({x0, a.house_y0, 0.001}, {1, 0, 0}, depth, {0, 1, 0}, width, 0.7f * inside, in_tex, in_light);
  b->AddQuad({x0, a.house_y0, a.house_height - 0.01}, {1, 0, 0}, depth, {0, 1, 0}, width, inside, in_tex, in_light);
  for (int i = rng.I(0, 3); i > 0; --i) {
    const size_t first = b->scene.AddBox({rng.U(x0 + 0.8, a.house_x1 - 0.8), rng.U(a.house_y0 + 0.8, a.house_y1 - 0.8), 0.0},
                                         rng.U(0, M_PI), {rng.U(0.4, 1.5), rng.U(0.4, 1.5), rng.U(0.4, 1.8)},
                                         FromHsv(NeutralHsv(&rng, 0.05, 0.5)));
    for (size_t k = first; k < b->scene.surfaces.size(); ++k) b->scene.surfaces[k].light = in_light;
  }
  // Openings, their reveals (the wall's thickness, wall-coloured) and the frames.
  for (const FrameSpec& f : a.frames) {
    b->scene.surfaces[b->facade].holes.push_back(b->FacadeRect({f.y0, f.y1, f.z0, f.z1}));
    const Rgb reveal = 0.85f * wall;
    b->AddQuad({a.facade_x, f.y1, f.z0}, {1, 0, 0}, t, {0, 0, 1}, f.z1 - f.z0, reveal, nullptr, 1.0f);
    b->AddQuad({a.facade_x, f.y0, f.z0}, {0, 0, 1}, f.z1 - f.z0, {1, 0, 0}, t, reveal, nullptr, 1.0f);
    b->AddQuad({a.facade_x, f.y0, f.z1}, {0, 1, 0}, f.y1 - f.y0, {1, 0, 0}, t, reveal, nullptr, 1.0f);
    if (f.z0 > 0.0) b->AddQuad({a.facade_x, f.y0, f.z0}, {1, 0, 0}, t, {0, 1, 0}, f.y1 - f.y0, reveal, nullptr, 1.0f);
    b->used.push_back(OuterRect(f));
    const bool red = f.id == "door";
    Rgb albedo;
    if (paint_frames) {
      const auto hsv = PaintHsv(&rng, red, b->ranges);
      (red ? cond.red_hsv : cond.blue_hsv) = hsv;
      albedo = FromHsv(hsv);
    } else if (rng.B(0.6)) {
      albedo = FromHsv(OtherHsv(&rng));  // a frame of another colour
      cond.distractors.push_back("other-colour " + f.id + " frame");
    } else {
      continue;  // the opening with no frame
    }
    b->PaintFrame(f.y0, f.y1, f.z0, f.z1, f.bar, f.left, f.top, f.right, f.bottom, albedo, static_cast<float>(rng.U(0, 0.4)));
  }
  // The ground.
  const auto ground_kind = static_cast<GroundTexture>(rng.I(0, static_cast<int>(GroundTexture::kCount) - 1));
  cond.ground_texture = Name(ground_kind);
  const auto ground_hsv = ground_kind == GroundTexture::kGrass ? Hsv(rng.U(70, 110), rng.U(0.3, 0.6), rng.U(0.25, 0.5))
                                                               : Hsv(rng.U(0, 360), rng.U(0, 0.15), rng.U(0.25, 0.7));
  const Rgb ground = FromHsv(ground_hsv);
  Surface g;
  g.unbounded = true;
  g.origin = {0, 0, 0}, g.a = {1, 0, 0}, g.b = {0, 1, 0};
  g.albedo = ground;
  g.texture = MakeGroundTexture(ground_kind, ground, rng.U(0.05, 0.25), 4.0, 0.008, &rng.g);
  b->scene.surfaces.push_back(g);
}

void ChooseLight(Builder* b) {
  Rng& rng = *b->rng;
  Conditions& cond = *b->cond;
  Lighting& L = b->scene.lighting;
  cond.outdoor = rng.B(0.5);
  if (cond.outdoor) {
    cond.ambient = rng.U(0.25, 0.6);
    cond.sun = rng.U(0.4, 1.0);
    L.ambient = static_cast<float>(cond.ambient) * Rgb(0.95f, 1.0f, 1.08f);
    L.sun = static_cast<float>(cond.sun) * Rgb(1.0f, 0.97f, 0.9f);
    const double el = rng.U(15, 70) * kDeg, az = rng.U(0, 360) * kDeg;
    L.towards_sun = Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    const auto sky_h = Hsv(rng.U(195, 225), rng.U(0.0, 0.2), rng.U(0.8, 1.0));
    const auto sky_z = Hsv(rng.U(200, 225), rng.U(0.1, 0.25), rng.U(0.6, 0.9));
    const float sky_scale = static_cast<float>((cond.ambient + cond.sun) * rng.U(0.8, 1.5));
    b->scene.background.horizon = sky_scale * FromHsv(sky_h);
    b->scene.background.zenith = sky_scale * FromHsv(sky_z);
    cond.background = "sky";
    // A shadow across the façade (a roof or a tree out of view) when the sun lights it.
    if (L.towards_sun.x() < -0.1 && rng.B(0.3)) {
      Surface& f = b->scene.surfaces[b->facade];
      const Eigen::Vector2d p(rng.U(0, f.length_a), rng.U(0, f.length_b));
      const double ang = rng.U(0, M_PI);
      const Eigen::Vector2d d(std::cos(ang), std::sin(ang)), n(-d.y(), d.x());
      ShadowPolygon poly;
      poly.points = {p - 100 * d, p + 100 * d, p + 100 * d + 100 * n, p - 100 * d + 100 * n};
      f.shadows.push_back(poly);
      cond.facade_shadow = true;
    }
  } else {
    cond.ambient = rng.U(0.6, 1.1);
    cond.sun = rng.U(0.0, 0.3);
    L.ambient = static_cast<float>(cond.ambient) * Rgb(1.05f, 1.0f, 0.9f);
    L.sun = static_cast<float>(cond.sun) * Rgb(1.0f, 0.95f, 0.85f);
    L.towards_sun = Eigen::Vector3d(-rng.U(0.2, 1.0), rng.U(-0.5, 0.5), rng.U(0.5, 1.5)).normalized();
    const Rgb hall = static_cast<float>(cond.ambient) * FromHsv(NeutralHsv(&rng, 0.3, 0.8));
    b->scene.background.horizon = hall;
    b->scene.background.zenith = 0.8f * hall;
    cond.background = "hall";
  }
}

double FacadeIrradiance(const Lighting& L) {
  const double sun = std::max(0.0, -L.towards_sun.x());
  return (L.ambient.mean() + sun * L.sun.mean());
}

// A camera at `position` whose optical axis is turned so that `target` is seen at pixel `at`, rolled by `roll_deg`.
CameraPose AimAt(const Lens& lens, const Eigen::Vector3d& position, const Eigen::Vector3d& target, const Eigen::Vector2d& at,
                 double roll_deg) {
  CameraPose p = LookAt(position, target, 0.0, 0.0, roll_deg);
  Eigen::Vector2d xy;
  if (!lens.Undistort(at, &xy)) return p;
  const Eigen::Vector3d want = Eigen::Vector3d(xy.x(), xy.y(), 1.0).normalized();
  // The rotation taking the optical axis to `want`, about their common normal.
  const Eigen::Vector3d axis = Eigen::Vector3d::UnitZ().cross(want);
  const double angle = std::atan2(axis.norm(), want.z());
  const Eigen::Matrix3d Q = axis.norm() < 1e-12 ? Eigen::Matrix3d::Identity()
                                                : Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  p.R_world_cam = p.R_world_cam * Q.transpose();
  return p;
}

// Points sampled on a frame for the truth: inside its bars, on its outline (1 mm inside), and
// the neighbourhood of each corner.
struct FrameSamples {
  std::vector<Eigen::Vector3d> band;                   // every painted bar, a grid
  std::array<std::vector<Eigen::Vector3d>, 4> corner;  // the corner's square, the bars beside it, the wall outside it
};

FrameSamples SampleFrame(const FrameSpec& f) {
  FrameSamples s;
  const double x = f.outer[0].x(), bar = f.bar, e = 1e-3;
  const double yl = f.outer[0].y(), yr = f.outer[1].y(), zt = f.outer[0].z(), zb = f.outer[2].z();
  auto grid = [&](double y0, double y1, double z0, double z1) {
    for (int i = 0; i < 24; ++i) {
      for (int j = 0; j < 4; ++j) {
        const double fa = (i + 0.5) / 24.0, fb = j / 3.0;
        const bool along_y = (y1 - y0) > (z1 - z0);
        const double y = along_y ? y0 + fa * (y1 - y0) : y0 + e + fb * (y1 - y0 - 2 * e);
        const double z = along_y ? z0 + e + fb * (z1 - z0 - 2 * e) : z0 + fa * (z1 - z0);
        s.band.emplace_back(x, y, z);
      }
    }
  };
  if (f.left) grid(f.y1, yl, zb, zt);
  if (f.right) grid(yr, f.y0, zb, zt);
  if (f.top) grid(yr, yl, f.z1, zt);
  if (f.bottom) grid(yr, yl, zb, f.z0);
  // Corner k: the corner point, its bar square, two bars' lengths along each side, and the wall
  // half a bar outside each side (not below the door: that is the ground).
  const double sy[4] = {-1, 1, 1, -1}, sz[4] = {-1, -1, 1, 1};  // inwards from corner k (left is +y)
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d c = f.outer[k];
    auto at = [&](double dy, double dz) { return Eigen::Vector3d(x, c.y() + sy[k] * dy, c.z() + sz[k] * dz); };
    auto& v = s.corner[k];
    for (double a : {e, 0.5 * bar, bar - e}) {
      for (double b2 : {e, 0.5 * bar, bar - e}) v.push_back(at(a, b2));
    }
    // No bottom bar (the door): its bottom corners are the side bars' ends on the floor.
    const bool floor_below = (k >= 2) && !f.bottom;
    for (double along : {1.5 * bar, 2.5 * bar}) {
      if (!floor_below) v.push_back(at(along, 0.5 * bar));
      v.push_back(at(0.5 * bar, along));
    }
    v.push_back(at(-0.5 * bar, 0.5 * bar));
    if (!floor_below) v.push_back(at(0.5 * bar, -0.5 * bar));
    if (!floor_below) v.push_back(at(-0.5 * bar, -0.5 * bar));
  }
  return s;
}

// Whether each point is seen by the camera: projected inside the image `margin` px clear, and the
// ray towards it first meets the façade there (nothing in front; the point is not in an opening).
std::vector<char> Seen(const Scene& scene, int facade, const Lens& lens, const CameraPose& pose,
                       const std::vector<Eigen::Vector3d>& pts, double margin, std::vector<char>* unoccluded = nullptr) {
  const auto px = lens.ProjectWithOpenCv(pose, pts);
  std::vector<char> out(pts.size(), 0);
  if (unoccluded) unoccluded->assign(pts.size(), 0);
  for (size_t i = 0; i < pts.size(); ++i) {
    if (!px[i].allFinite() || !lens.InImage(px[i], margin)) continue;
    const Eigen::Vector3d d = pts[i] - pose.position;
    const double dist = d.norm();
    const Hit h = Rasteriser::Trace(scene, pose.position, d / dist);
    const bool clear = h.surface == facade && std::abs(h.t - dist) < 1e-6 * std::max(1.0, dist);
    if (unoccluded) (*unoccluded)[i] = clear;
    out[i] = clear;
  }
  return out;
}

std::vector<FrameTruth> ComputeTruth(const ArenaSpec& arena, const Scene& scene, int facade, const Lens& lens,
                                     const CameraPose& pose) {
  std::vector<FrameTruth> out;
  for (const FrameSpec& f : arena.frames) {
    FrameTruth t;
    t.id = f.id;
    std::vector<Eigen::Vector3d> corners(f.outer.begin(), f.outer.end());
    corners.insert(corners.end(), f.inner.begin(), f.inner.end());
    const auto px = lens.ProjectWithOpenCv(pose, corners);
    for (int k = 0; k < 4; ++k) t.outer[k] = px[k], t.inner[k] = px[4 + k];
    const FrameSamples s = SampleFrame(f);
    std::vector<char> in_image_clear;
    const auto seen = Seen(scene, facade, lens, pose, s.band, 4.0, &in_image_clear);
    const auto seen_any = Seen(scene, facade, lens, pose, s.band, 0.0);
    const auto px_band = lens.ProjectWithOpenCv(pose, s.band);
    size_t n_seen = 0, n_any = 0;
    for (size_t i = 0; i < s.band.size(); ++i) {
      n_seen += seen[i], n_any += seen_any[i];
      // In the image but hidden: something stands in front.
      if (px_band[i].allFinite() && lens.InImage(px_band[i], 0.0) && !seen_any[i]) t.occluded = true;
    }
    t.fully_visible = n_seen == s.band.size();
    t.partly_visible = n_any > 0 && !t.fully_visible;
    for (int k = 0; k < 4; ++k) {
      const auto v = Seen(scene, facade, lens, pose, s.corner[k], 1.0);
      t.corner_visible[k] = t.outer[k].allFinite() && lens.InImage(t.outer[k], 3.0) &&
                            std::all_of(v.begin(), v.end(), [](char c) { return c != 0; });
    }
    t.height_px = std::min((t.outer[3] - t.outer[0]).norm(), (t.outer[2] - t.outer[1]).norm());
    // The band's width at the middle of each painted side.
    double bar_sum = 0;
    int bars = 0;
    auto mid = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return Eigen::Vector3d(0.5 * (a + b)); };
    const std::pair<bool, int> sides[4] = {{f.top, 0}, {f.right, 1}, {f.bottom, 2}, {f.left, 3}};
    for (const auto& [painted, k] : sides) {
      if (!painted) continue;
      const int k2 = (k + 1) % 4;
      const auto m = lens.ProjectWithOpenCv(pose, {mid(f.outer[k], f.outer[k2]), mid(f.inner[k], f.inner[k2])});
      if (m[0].allFinite() && m[1].allFinite()) bar_sum += (m[0] - m[1]).norm(), ++bars;
    }
    t.bar_px = bars > 0 ? bar_sum / bars : 0.0;
    const Eigen::Vector3d centre = 0.25 * (f.outer[0] + f.outer[1] + f.outer[2] + f.outer[3]);
    const Eigen::Vector3d to_cam = pose.position - centre;
    t.distance_m = to_cam.norm();
    t.view_angle_deg = std::acos(std::clamp(-to_cam.x() / to_cam.norm(), -1.0, 1.0)) / kDeg;
    out.push_back(t);
  }
  return out;
}

Eigen::Vector3d FrameCentre(const FrameSpec& f) { return 0.25 * (f.outer[0] + f.outer[1] + f.outer[2] + f.outer[3]); }

// A point on the ground the camera sees, `near`-`far` m ahead along its view, within its field.
bool GroundPointInView(const Lens& lens, const CameraPose& pose, double near, double far, Rng* rng, Eigen::Vector3d* out) {
  for (int tries = 0; tries < 30; ++tries) {
    Eigen::Vector2d xy;
    const Eigen::Vector2d px(rng->U(0.05, 0.95) * lens.spec().width, rng->U(0.3, 1.0) * lens.spec().height);
    if (!lens.Undistort(px, &xy)) continue;
    const Eigen::Vector3d d = pose.R_world_cam * Eigen::Vector3d(xy.x(), xy.y(), 1.0);
    if (d.z() > -1e-3) continue;
    const double t = -pose.position.z() / d.z();
    const Eigen::Vector3d p = pose.position + t * d;
    const double ahead = std::hypot(p.x() - pose.position.x(), p.y() - pose.position.y());
    if (ahead < near || ahead > far) continue;
    *out = p;
    return true;
  }
  return false;
}

Rgb DistractorColour(Rng* rng, const ConditionRanges& r, std::string* name) {
  const double pick = rng->U(0, 1);
  *name = pick < 0.4 ? "red" : pick < 0.8 ? "blue" : "other";
  if (pick < 0.8) return FromHsv(PaintHsv(rng, pick < 0.4, r));
  return FromHsv(OtherHsv(rng));
}

void AddCar(Builder* b, const Eigen::Vector3d& at, const Rgb& paint) {
  Rng& rng = *b->rng;
  Scene& s = b->scene;
  const double yaw = rng.U(0, 2 * M_PI), L = rng.U(3.8, 4.6), W = rng.U(1.7, 1.9);
  const double body_h = rng.U(0.65, 0.8), clearance = 0.3, cabin_l = L * rng.U(0.48, 0.6), cabin_h = rng.U(0.42, 0.55);
  const Eigen::Vector3d ex(std::cos(yaw), std::sin(yaw), 0), ey(-std::sin(yaw), std::cos(yaw), 0);
  for (int i : {-1, 1}) {
    for (int j : {-1, 1}) {
      s.AddBox(at + i * 0.33 * L * ex + j * 0.42 * W * ey, yaw, {0.62, 0.22, 0.62}, Rgb(0.03f, 0.03f, 0.03f));
    }
  }
  s.AddBox(at + Eigen::Vector3d(0, 0, clearance), yaw, {L, W, body_h}, paint);
  const double shift = rng.U(-0.15, 0.05) * L;
  const size_t cabin = s.AddBox(at + shift * ex + Eigen::Vector3d(0, 0, clearance + body_h), yaw, {cabin_l, W - 0.12, cabin_h}, paint);
  // Glass on the cabin's four sides, pillars and roof line left in the car's paint.
  const Rgb glass = FromHsv(NeutralHsv(&rng, 0.05, 0.3));
  const double pillar = rng.U(0.06, 0.15), roof = rng.U(0.05, 0.1), sill = rng.U(0.03, 0.08);
  for (size_t k = cabin; k < cabin + 4; ++k) {
    Surface& f = s.surfaces[k];
    f.paints.push_back({{pillar, f.length_a - pillar, sill, f.length_b - roof}, glass, 0.0f});
  }
  // Tail and head lights: small red and white paints on the body's ends.
  const size_t body = cabin - 6;
  for (size_t k : {body, body + 1}) {
    Surface& f = s.surfaces[k];
    f.paints.push_back({{0.1, 0.35, 0.4 * f.length_b, 0.7 * f.length_b}, k == body ? Rgb(0.6f, 0.02f, 0.02f) : Rgb(0.9f, 0.9f, 0.85f), 0.0f});
    f.paints.push_back({{f.length_a - 0.35, f.length_a - 0.1, 0.4 * f.length_b, 0.7 * f.length_b},
                        k == body ? Rgb(0.6f, 0.02f, 0.02f) : Rgb(0.9f, 0.9f, 0.85f), 0.0f});
  }
}

// Red, blue and other objects that are not frames. `frames_painted`: the scene's frames are red and
// blue (then nothing is painted on the façade next to them).
void AddDistractors(Builder* b, const Lens& lens, const CameraPose& pose, int count, bool need_red_or_blue) {
  Rng& rng = *b->rng;
  for (int i = 0; i < count; ++i) {
    std::string colour_name;
    Rgb colour = DistractorColour(&rng, b->ranges, &colour_name);
    if (need_red_or_blue && i == 0 && colour_name == "other") {
      colour = FromHsv(PaintHsv(&rng, true, b->ranges)), colour_name = "red";
    }
    const double pick = rng.U(0, 1);
    Eigen::Vector3d g;
    Rect3 r;
    if (pick < 0.25) {
      if (!GroundPointInView(lens, pose, 1.5, 12.0, &rng, &g) || g.x() > b->arena.facade_x - 0.6) continue;
      b->scene.AddBox(g, rng.U(0, M_PI), {rng.U(0.3, 1.2), rng.U(0.3, 1.2), rng.U(0.3, 1.2)}, colour);
      b->cond->distractors.push_back(colour_name + " box");
    } else if (pick < 0.5) {
      if (!b->FreeFacadeSpot(rng.U(0.3, 1.4), rng.U(0.3, 1.4), 0.0, &r)) continue;
      b->PaintOnFacade(r, colour, 0.2f);
      b->cond->distractors.push_back(colour_name + " filled rectangle");
    } else if (pick < 0.65) {
      const double w = rng.U(0.5, 1.5), h = rng.U(0.5, 1.5), bar = rng.U(0.05, 0.15);
      if (!b->FreeFacadeSpot(w, h, 0.0, &r)) continue;
      const Rgb other = FromHsv(OtherHsv(&rng));
      b->PaintFrame(r.y0 + bar, r.y1 - bar, r.z0 + bar, r.z1 - bar, bar, true, true, true, true, other, 0.2f);
      b->cond->distractors.push_back("other-colour frame");
    } else if (pick < 0.8) {
      if (!GroundPointInView(lens, pose, 4.0, 14.0, &rng, &g) || g.x() > b->arena.facade_x - 3.0) continue;
      if (colour_name == "other") colour = FromHsv(PaintHsv(&rng, rng.B(0.5), b->ranges)), colour_name = "red/blue";
      AddCar(b, g, colour);
      b->cond->distractors.push_back(colour_name + " car");
    } else {
      // A beam or pipe: a thin bar on the façade, or a standing post.
      if (rng.B(0.5)) {
        const bool horizontal = rng.B(0.5);
        const double len = rng.U(1.0, 3.0), th = rng.U(0.04, 0.15);
        if (!b->FreeFacadeSpot(horizontal ? len : th, horizontal ? th : std::min(len, 2.5), 0.0, &r)) continue;
        b->PaintOnFacade(r, colour, 0.2f);
        b->cond->distractors.push_back(colour_name + " bar on the façade");
      } else {
        if (!GroundPointInView(lens, pose, 1.5, 12.0, &rng, &g) || g.x() > b->arena.facade_x - 0.3) continue;
        const double th = rng.U(0.05, 0.15);
        b->scene.AddBox(g, rng.U(0, M_PI), {th, th, rng.U(1.0, 3.0)}, colour);
        b->cond->distractors.push_back(colour_name + " post");
      }
    }
  }
}

// Something between the camera and point q of a frame: a pole, a box on the ground (a crate, a
// person) or a sign on a stand, never red or blue.
void AddOccluder(Builder* b, const CameraPose& pose, const Eigen::Vector3d& q) {
  Rng& rng = *b->rng;
  const double f = rng.U(0.3, 0.8);
  const Eigen::Vector3d p = pose.position + f * (q - pose.position);
  const Rgb colour = FromHsv(rng.B(0.5) ? NeutralHsv(&rng, 0.05, 0.9) : OtherHsv(&rng));
  const double pick = rng.U(0, 1);
  const Eigen::Vector3d side = Eigen::Vector3d(-(q - pose.position).y(), (q - pose.position).x(), 0).normalized();
  if (pick < 0.4) {
    const double w = rng.U(0.04, 0.25);
    b->scene.AddBox(Eigen::Vector3d(p.x(), p.y(), 0) + rng.U(-0.5, 0.5) * w * side, rng.U(0, M_PI), {w, w, rng.U(2.6, 4.0)}, colour);
    b->cond->occluders.push_back("pole");
  } else if (pick < 0.75) {
    const double w = rng.U(0.3, 0.7), h = std::max(p.z() + rng.U(-0.2, 0.4), 0.3);
    b->scene.AddBox(Eigen::Vector3d(p.x(), p.y(), 0) + rng.U(-0.5, 0.5) * w * side, rng.U(0, M_PI), {w, w, h}, colour);
    b->cond->occluders.push_back("box");
  } else {
    const double w = rng.U(0.3, 1.0), h = rng.U(0.3, 1.0);
    const Eigen::Vector3d c = p + rng.U(-0.4, 0.4) * w * side + Eigen::Vector3d(0, 0, rng.U(-0.4, 0.4) * h);
    const Eigen::Vector3d dir = (q - pose.position).normalized();
    b->scene.AddBox(Eigen::Vector3d(c.x(), c.y(), c.z() - 0.5 * h), std::atan2(dir.y(), dir.x()), {0.03, w, h}, colour);
    b->cond->occluders.push_back("sign");
  }
}

CameraEffects DrawEffects(Rng* rng, const ConditionRanges& r, const Overrides& o, bool have_h264) {
  CameraEffects e;
  e.optical_blur_sigma_px = rng->U(0, r.optical_blur_max_px);
  if (rng->B(0.5)) e.motion_blur_px = rng->U(0, r.motion_blur_max_px), e.motion_blur_angle_deg = rng->U(0, 180);
  e.noise_sigma = rng->U(0, r.noise_max);
  e.vignetting = rng->U(0, r.vignetting_max);
  e.wb_red = rng->U(r.wb_min, r.wb_max), e.wb_blue = rng->U(r.wb_min, r.wb_max);
  e.gamma = rng->U(r.gamma_min, r.gamma_max);
  e.bayer = rng->B(r.bayer_probability);
  const double c = rng->U(0, 1);
  const int quality = rng->I(r.jpeg_quality_min, r.jpeg_quality_max);
  if (c < r.jpeg_probability) {
    e.compression = CameraEffects::Compression::kJpeg, e.jpeg_quality = quality;
  } else if (c < r.jpeg_probability + r.h264_probability && have_h264) {
    e.compression = CameraEffects::Compression::kH264;
  }
  if (o.clean) {
    e.optical_blur_sigma_px = e.motion_blur_px = e.noise_sigma = e.vignetting = 0;
    e.wb_red = e.wb_blue = 1, e.gamma = 2.2, e.bayer = false;
    e.compression = CameraEffects::Compression::kNone;
  }
  if (o.jpeg_quality) e.compression = CameraEffects::Compression::kJpeg, e.jpeg_quality = *o.jpeg_quality;
  if (o.h264) e.compression = CameraEffects::Compression::kH264;
  if (o.uncompressed) e.compression = CameraEffects::Compression::kNone;
  return e;
}

}  // namespace

std::string Name(ViewKind kind) {
  switch (kind) {
    case ViewKind::kFull: return "full";
    case ViewKind::kPartial: return "partial";
    case ViewKind::kNegative: return "negative";
  }
  return "?";
}

bool ParseViewKind(const std::string& name, ViewKind* kind) {
  for (ViewKind k : {ViewKind::kFull, ViewKind::kPartial, ViewKind::kNegative}) {
    if (Name(k) == name) return *kind = k, true;
  }
  return false;
}

Generator::Generator(const ArenaSpec& arena, const CameraSpec& camera, const ConditionRanges& ranges)
    : arena_(arena), ranges_(ranges), raster_(camera) {}

GeneratedImage Generator::Generate(ViewKind kind, uint64_t seed, const Overrides& o, const H264RoundTrip* h264) const {
  Rng rng(seed * 3 + static_cast<uint64_t>(kind));
  GeneratedImage img;
  Conditions& cond = img.conditions;
  cond.kind = kind, cond.seed = seed;
  Builder b{arena_, ranges_, &rng, Scene(), &cond, -1, {}};
  BuildHouse(&b, kind != ViewKind::kNegative);
  ChooseLight(&b);
  const Lens& lens = raster_.lens();
  const int W = lens.spec().width, H = lens.spec().height;
  const double dmin = o.distance_min_m.value_or(ranges_.distance_min_m), dmax = o.distance_max_m.value_or(ranges_.distance_max_m);

  // The pose: aimed at a frame (or between both), from the drawn distance, azimuth, elevation and roll.
  const FrameSpec& door = arena_.Frame("door");
  const FrameSpec& window = arena_.Frame("window");
  const bool partial_by_occluder = kind == ViewKind::kPartial && rng.B(0.45);
  CameraPose pose;
  std::vector<FrameTruth> truth;
  for (int attempt = 0; attempt < 80; ++attempt) {
    const double pick = rng.U(0, 1);
    Eigen::Vector3d target;
    if (pick < 0.45) target = FrameCentre(door), cond.target = "door";
    else if (pick < 0.9 || kind == ViewKind::kPartial) target = FrameCentre(window), cond.target = "window";
    else target = 0.5 * (FrameCentre(door) + FrameCentre(window)), cond.target = "both";
    if (kind == ViewKind::kNegative) {
      target = Eigen::Vector3d(arena_.facade_x, rng.U(arena_.house_y0, arena_.house_y1), rng.U(0.3, 2.5));
      cond.target = "façade";
    }
    const bool border = kind == ViewKind::kPartial && !partial_by_occluder;
    // Distance from the target along the line of sight, its azimuth and elevation from the
    // façade's normal (the camera's height kept within 0.3-3.5 m).
    const double r = border ? rng.U(dmin, std::min(dmax, 8.0)) : rng.U(dmin, dmax);
    const double az = rng.U(-ranges_.azimuth_max_deg, ranges_.azimuth_max_deg) * kDeg;
    double el = rng.U(-ranges_.elevation_max_deg, ranges_.elevation_max_deg) * kDeg;
    const double z = std::clamp(target.z() + r * std::sin(el), 0.3, 3.5);
    el = std::asin(std::clamp((z - target.z()) / r, -1.0, 1.0));
    const double d = r * std::cos(el) * std::cos(az);
    const Eigen::Vector3d position(arena_.facade_x - d, target.y() + r * std::cos(el) * std::sin(az), z);
    const double roll = rng.U(-ranges_.roll_max_deg, ranges_.roll_max_deg);
    Eigen::Vector2d at;
    if (border) {
      // The target's centre within 70 % of its half size either side of a border (or of two).
      const FrameSpec& f = cond.target == "door" ? door : window;
      const double hw = lens.spec().fx * 0.5 * (f.outer[0] - f.outer[1]).norm() / r;
      const double hh = lens.spec().fy * 0.5 * (f.outer[0] - f.outer[3]).norm() / r;
      const int side = rng.I(0, 5);
      const double du = rng.U(-0.7, 0.7) * hw, dv = rng.U(-0.7, 0.7) * hh;
      const double su = rng.U(0.15, 0.85) * W, sv = rng.U(0.15, 0.85) * H;
      const double left = du, right = W - 1 - du, top = dv, bottom = H - 1 - dv;
      at = side == 0 ? Eigen::Vector2d(left, sv)
           : side == 1 ? Eigen::Vector2d(right, sv)
           : side == 2 ? Eigen::Vector2d(su, top)
           : side == 3 ? Eigen::Vector2d(su, bottom)
           : side == 4 ? Eigen::Vector2d(rng.B(0.5) ? left : right, top)
                       : Eigen::Vector2d(rng.B(0.5) ? left : right, bottom);
    } else {
      at = Eigen::Vector2d(rng.U(0.2, 0.8) * W, rng.U(0.2, 0.8) * H);
    }
    pose = AimAt(lens, position, target, at, roll);
    cond.facade_distance_m = d, cond.azimuth_deg = az / kDeg, cond.elevation_deg = el / kDeg, cond.roll_deg = roll;
    truth = ComputeTruth(arena_, b.scene, b.facade, lens, pose);
    if (kind == ViewKind::kNegative) break;
    const FrameTruth& td = truth[0];
    const FrameTruth& tw = truth[1];
    const bool aimed_full = cond.target == "door" ? td.fully_visible : cond.target == "window" ? tw.fully_visible
                                                                                                 : (td.fully_visible || tw.fully_visible);
    const bool aimed_partial = cond.target == "door" ? td.partly_visible : cond.target == "window" ? tw.partly_visible
                                                                                                     : (td.partly_visible || tw.partly_visible);
    if ((kind == ViewKind::kFull || partial_by_occluder) && aimed_full) break;
    if (border && aimed_partial) break;
  }
  img.pose = pose;

  // Occluders (partial views), distractors (negatives always, full views sometimes).
  if (partial_by_occluder) {
    const FrameSpec& f = cond.target == "door" ? door : cond.target == "window" ? window : (rng.B(0.5) ? door : window);
    const FrameSamples s = SampleFrame(f);
    for (int n = rng.I(1, 2); n > 0; --n) {
      const bool at_corner = rng.B(0.5);
      const Eigen::Vector3d q = at_corner ? f.outer[rng.I(0, 3)] : s.band[rng.I(0, static_cast<int>(s.band.size()) - 1)];
      AddOccluder(&b, pose, q);
    }
  }
  if (kind == ViewKind::kNegative) {
    AddDistractors(&b, lens, pose, rng.I(2, 5), true);
  } else if (rng.B(0.35)) {
    const size_t before = b.scene.surfaces.size();
    const auto before_paints = b.scene.surfaces[b.facade].paints.size();
    AddDistractors(&b, lens, pose, rng.I(1, 2), false);
    // In a full view nothing may stand in front of the frames it was drawn for.
    if (kind == ViewKind::kFull) {
      const auto check = ComputeTruth(arena_, b.scene, b.facade, lens, pose);
      for (size_t k = 0; k < truth.size(); ++k) {
        if (truth[k].fully_visible && !check[k].fully_visible) {
          b.scene.surfaces.resize(before);
          b.scene.surfaces[b.facade].paints.resize(before_paints);
          cond.distractors.clear();
          break;
        }
      }
    }
  }
  img.frames = ComputeTruth(arena_, b.scene, b.facade, lens, pose);

  // Exposure: the auto-exposure puts a white wall at 0.8 of full scale, times its error.
  cond.effects = DrawEffects(&rng, ranges_, o, h264 != nullptr || o.h264);
  cond.brightness = o.clean ? 1.0 : rng.U(ranges_.brightness_min, ranges_.brightness_max);
  cond.effects.exposure = cond.brightness * 0.8 / FacadeIrradiance(b.scene.lighting);
  const cv::Mat radiance = raster_.Render(b.scene, pose, &img.supersampled_fraction);
  img.rgb = ApplyCameraEffects(radiance, cond.effects, lens.spec(), seed);
  if (cond.effects.compression == CameraEffects::Compression::kJpeg) {
    img.rgb = JpegRoundTrip(img.rgb, cond.effects.jpeg_quality);
  } else if (cond.effects.compression == CameraEffects::Compression::kH264) {
    if (h264) {
      img.rgb = (*h264)(img.rgb, seed);
    } else {
      cond.effects.compression = CameraEffects::Compression::kNone;
    }
  }
  return img;
}

std::string TruthJson(const GeneratedImage& img, const std::string& file) {
  using nlohmann::json;
  const Conditions& c = img.conditions;
  const CameraEffects& e = c.effects;
  json j;
  j["image"] = file;
  j["kind"] = Name(c.kind);
  j["seed"] = c.seed;
  j["target"] = c.target;
  j["pose"] = {{"facade_distance_m", c.facade_distance_m}, {"azimuth_deg", c.azimuth_deg}, {"elevation_deg", c.elevation_deg},
               {"roll_deg", c.roll_deg}};
  j["scene"] = {{"wall_texture", c.wall_texture}, {"ground_texture", c.ground_texture}, {"background", c.background},
                {"wall_hsv", c.wall_hsv}, {"red_hsv", c.red_hsv}, {"blue_hsv", c.blue_hsv}, {"outdoor", c.outdoor},
                {"ambient", c.ambient}, {"sun", c.sun}, {"facade_shadow", c.facade_shadow},
                {"distractors", c.distractors}, {"occluders", c.occluders}};
  j["camera"] = {{"brightness", c.brightness}, {"optical_blur_sigma_px", e.optical_blur_sigma_px},
                 {"motion_blur_px", e.motion_blur_px}, {"motion_blur_angle_deg", e.motion_blur_angle_deg},
                 {"vignetting", e.vignetting}, {"wb_red", e.wb_red}, {"wb_blue", e.wb_blue}, {"gamma", e.gamma},
                 {"bayer", e.bayer}, {"noise_sigma", e.noise_sigma}, {"compression", CompressionName(e.compression)},
                 {"jpeg_quality", e.compression == CameraEffects::Compression::kJpeg ? e.jpeg_quality : 0}};
  json frames = json::array();
  for (const FrameTruth& t : img.frames) {
    json f;
    f["id"] = t.id;
    auto pts = [](const std::array<Eigen::Vector2d, 4>& p) {
      json a = json::array();
      for (const auto& q : p) a.push_back(q.allFinite() ? json::array({q.x(), q.y()}) : json(nullptr));
      return a;
    };
    f["outer"] = pts(t.outer);
    f["inner"] = pts(t.inner);
    f["corner_visible"] = t.corner_visible;
    f["fully_visible"] = t.fully_visible;
    f["partly_visible"] = t.partly_visible;
    f["occluded"] = t.occluded;
    f["height_px"] = t.height_px;
    f["bar_px"] = t.bar_px;
    f["distance_m"] = t.distance_m;
    f["view_angle_deg"] = t.view_angle_deg;
    frames.push_back(f);
  }
  j["frames"] = frames;
  return j.dump();
}

}  // namespace imav::imagery
