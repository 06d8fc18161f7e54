#include "imav_common/arena.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace imav {
namespace {

[[noreturn]] void Fail(const std::string& key, const std::string& problem) {
  throw ArenaError("arena: '" + key + "': " + problem);
}

YAML::Node Child(const YAML::Node& node, const std::string& parent_key, const std::string& name) {
  const std::string key = parent_key.empty() ? name : parent_key + "." + name;
  if (!node.IsMap()) Fail(parent_key.empty() ? "<root>" : parent_key, "must be a mapping");
  YAML::Node child = node[name];
  if (!child) Fail(key, "missing key");
  return child;
}

double Number(const YAML::Node& node, const std::string& key) {
  double value = 0.0;
  try {
    value = node.as<double>();
  } catch (const YAML::Exception&) {
    Fail(key, "must be a number");
  }
  if (!std::isfinite(value)) Fail(key, "must be finite");
  return value;
}

double Positive(const YAML::Node& node, const std::string& key) {
  const double value = Number(node, key);
  if (value <= 0.0) Fail(key, "must be positive, got " + std::to_string(value));
  return value;
}

template <int N>
Eigen::Matrix<double, N, 1> Vector(const YAML::Node& node, const std::string& key) {
  if (!node.IsSequence() || node.size() != N) {
    Fail(key, "must be a list of " + std::to_string(N) + " numbers");
  }
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) v[i] = Number(node[i], key + "[" + std::to_string(i) + "]");
  return v;
}

Eigen::Vector3d Colour(const YAML::Node& node, const std::string& key) {
  const Eigen::Vector3d c = Vector<3>(node, key);
  if ((c.array() < 0.0).any() || (c.array() > 1.0).any()) Fail(key, "components must be in [0, 1]");
  return c;
}

bool Overlap(const FacadeRect& a, const FacadeRect& b) {
  return a.y0 < b.y1 && b.y0 < a.y1 && a.z0 < b.z1 && b.z0 < a.z1;
}

Landmark ParseLandmark(const YAML::Node& entries, const std::string& id, const Box& house) {
  const std::string key = "entries." + id;
  const YAML::Node node = Child(entries, "entries", id);
  Landmark lm;
  lm.id = id;
  const double centre_y = Number(Child(node, key, "centre_y"), key + ".centre_y");
  const double bottom_z = Number(Child(node, key, "bottom_z"), key + ".bottom_z");
  const double width = Positive(Child(node, key, "width"), key + ".width");
  const double height = Positive(Child(node, key, "height"), key + ".height");
  lm.frame_bar = Positive(Child(node, key, "frame_bar"), key + ".frame_bar");
  lm.colour = Colour(Child(node, key, "colour"), key + ".colour");
  if (bottom_z < 0.0) Fail(key + ".bottom_z", "must not be below the floor");
  lm.opening = {centre_y - width / 2, centre_y + width / 2, bottom_z, bottom_z + height};

  const YAML::Node sides = Child(node, key, "frame_sides");
  if (!sides.IsSequence() || sides.size() == 0) Fail(key + ".frame_sides", "must be a non-empty list");
  std::set<std::string> seen;
  for (const auto& s : sides) {
    const std::string side = s.as<std::string>("");
    if (side != "left" && side != "top" && side != "right" && side != "bottom") {
      Fail(key + ".frame_sides", "unknown side '" + side + "' (left, top, right, bottom)");
    }
    if (!seen.insert(side).second) Fail(key + ".frame_sides", "side '" + side + "' listed twice");
    lm.frame_sides.push_back(side);
  }
  if (!seen.count("left") || !seen.count("right") || !seen.count("top")) {
    Fail(key + ".frame_sides", "needs at least left, top and right (its corners come from them)");
  }
  const bool has_bottom = seen.count("bottom") > 0;
  const bool on_floor = bottom_z == 0.0;
  if (!has_bottom && !on_floor) {
    Fail(key + ".bottom_z", "a frame without a bottom bar must stand on the floor (bottom_z 0)");
  }
  if (has_bottom && bottom_z < lm.frame_bar) {
    Fail(key + ".bottom_z", "leaves no room for the bottom bar above the floor");
  }

  // Frame outer extent: the opening grown by one bar on each framed side. Left is +y from outside.
  const FacadeRect& o = lm.opening;
  const double b = lm.frame_bar;
  const FacadeRect outer{o.y0 - b, o.y1 + b, has_bottom ? o.z0 - b : o.z0, o.z1 + b};
  for (const auto& side : lm.frame_sides) {
    if (side == "left") lm.bars.push_back({o.y1, outer.y1, outer.z0, outer.z1});
    if (side == "right") lm.bars.push_back({outer.y0, o.y0, outer.z0, outer.z1});
    if (side == "top") lm.bars.push_back({o.y0, o.y1, o.z1, outer.z1});
    if (side == "bottom") lm.bars.push_back({o.y0, o.y1, outer.z0, o.z0});
  }
  if (outer.y0 < house.min.y() || outer.y1 > house.max.y() || outer.z1 > house.max.z()) {
    Fail(key, "frame does not fit inside the façade wall");
  }
  const double x = house.min.x();
  lm.outer_corners[kTopLeft] = {x, outer.y1, outer.z1};
  lm.outer_corners[kTopRight] = {x, outer.y0, outer.z1};
  lm.outer_corners[kBottomRight] = {x, outer.y0, outer.z0};
  lm.outer_corners[kBottomLeft] = {x, outer.y1, outer.z0};
  return lm;
}

// The façade wall as boxes around its openings: vertical strips between opening edges, each split
// in z where an opening crosses it.
void AddFacade(const Arena& arena, std::vector<Box>* solids) {
  const Box& h = arena.house;
  const double x0 = h.min.x(), x1 = h.min.x() + arena.wall_thickness;
  const std::vector<FacadeRect> holes = {arena.door.opening, arena.window.opening};
  std::vector<double> ys = {h.min.y(), h.max.y()};
  for (const auto& r : holes) ys.insert(ys.end(), {r.y0, r.y1});
  std::sort(ys.begin(), ys.end());
  for (size_t i = 0; i + 1 < ys.size(); ++i) {
    const double ya = ys[i], yb = ys[i + 1];
    if (yb - ya < 1e-9) continue;
    std::vector<std::pair<double, double>> cuts;
    for (const auto& r : holes) {
      if (r.y0 <= ya && yb <= r.y1) cuts.push_back({r.z0, r.z1});
    }
    std::sort(cuts.begin(), cuts.end());
    double z = h.min.z();
    int part = 0;
    auto emit = [&](double za, double zb) {
      if (zb - za < 1e-9) return;
      std::ostringstream name;
      name << "facade_" << i << "_" << part++;
      solids->push_back({name.str(), {x0, ya, za}, {x1, yb, zb}});
    };
    for (const auto& c : cuts) {
      emit(z, c.first);
      z = std::max(z, c.second);
    }
    emit(z, h.max.z());
  }
}

void AddOtherWalls(const Arena& arena, std::vector<Box>* solids) {
  const Box& h = arena.house;
  const double t = arena.wall_thickness;
  solids->push_back({"wall_back", {h.max.x() - t, h.min.y(), h.min.z()}, h.max});
  solids->push_back({"wall_right", h.min, {h.max.x(), h.min.y() + t, h.max.z()}});
  solids->push_back({"wall_left", {h.min.x(), h.max.y() - t, h.min.z()}, h.max});
  solids->push_back({"roof", {h.min.x(), h.min.y(), h.max.z() - t}, h.max});
}

}  // namespace

Eigen::Vector3d Landmark::OpeningCentre(double facade_x) const {
  return {facade_x, (opening.y0 + opening.y1) / 2, (opening.z0 + opening.z1) / 2};
}

const Landmark& Arena::LandmarkById(const std::string& id) const {
  if (id == door.id) return door;
  if (id == window.id) return window;
  throw ArenaError("arena: unknown landmark '" + id + "' (door, window)");
}

Arena ParseArena(const std::string& yaml_text) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ArenaError(std::string("arena: not valid YAML: ") + e.what());
  }
  if (!root.IsMap()) throw ArenaError("arena: the file must be a YAML mapping");

  Arena a;
  a.world_frame = Child(root, "", "world_frame").as<std::string>("");
  if (a.world_frame.empty()) Fail("world_frame", "must be a non-empty string");

  const YAML::Node ground = Child(root, "", "ground");
  a.ground_size = Vector<2>(Child(ground, "ground", "size"), "ground.size");
  if ((a.ground_size.array() <= 0.0).any()) Fail("ground.size", "must be positive");
  a.ground_centre = Vector<2>(Child(ground, "ground", "centre"), "ground.centre");
  a.ground_colour = Colour(Child(ground, "ground", "colour"), "ground.colour");
  a.sky_colour = Colour(Child(root, "", "sky_colour"), "sky_colour");

  const YAML::Node house = Child(root, "", "house");
  a.house.name = "house";
  a.house.min = Vector<3>(Child(house, "house", "min"), "house.min");
  a.house.max = Vector<3>(Child(house, "house", "max"), "house.max");
  if ((a.house.max - a.house.min).minCoeff() <= 0.0) Fail("house.max", "must exceed house.min on every axis");
  if (a.house.min.z() != 0.0) Fail("house.min", "the house must stand on the floor (z 0)");
  a.wall_thickness = Positive(Child(house, "house", "wall_thickness"), "house.wall_thickness");
  if (2 * a.wall_thickness >= (a.house.max - a.house.min).head<2>().minCoeff()) {
    Fail("house.wall_thickness", "leaves no room inside the house");
  }
  a.wall_colour = Colour(Child(house, "house", "wall_colour"), "house.wall_colour");
  a.interior_colour = Colour(Child(house, "house", "interior_colour"), "house.interior_colour");

  const YAML::Node entries = Child(root, "", "entries");
  a.door = ParseLandmark(entries, "door", a.house);
  a.window = ParseLandmark(entries, "window", a.house);
  if (a.door.opening.z0 != 0.0) Fail("entries.door.bottom_z", "the door must touch the floor (0)");
  const FacadeRect door_outer{a.door.outer_corners[kTopRight].y(), a.door.outer_corners[kTopLeft].y(),
                              a.door.outer_corners[kBottomLeft].z(), a.door.outer_corners[kTopLeft].z()};
  const FacadeRect window_outer{a.window.outer_corners[kTopRight].y(), a.window.outer_corners[kTopLeft].y(),
                                a.window.outer_corners[kBottomLeft].z(), a.window.outer_corners[kTopLeft].z()};
  if (Overlap(door_outer, window_outer)) Fail("entries", "door and window frames overlap");

  const YAML::Node points = Child(root, "", "points");
  if (!points.IsMap()) Fail("points", "must be a mapping of name to [x, y, z]");
  for (const auto& kv : points) {
    const std::string name = kv.first.as<std::string>();
    a.points[name] = Vector<3>(kv.second, "points." + name);
  }
  if (!a.points.count("takeoff")) Fail("points.takeoff", "missing key");

  const YAML::Node lz = Child(root, "", "landing_zone");
  a.landing_zone_centre = Vector<3>(Child(lz, "landing_zone", "centre"), "landing_zone.centre");
  a.landing_zone_radius = Positive(Child(lz, "landing_zone", "radius"), "landing_zone.radius");
  const Eigen::Vector3d inner_min = a.house.min.array() + a.wall_thickness;
  const Eigen::Vector3d inner_max = a.house.max.array() - a.wall_thickness;
  const Eigen::Vector3d& c = a.landing_zone_centre;
  if (c.x() - a.landing_zone_radius < inner_min.x() || c.x() + a.landing_zone_radius > inner_max.x() ||
      c.y() - a.landing_zone_radius < inner_min.y() || c.y() + a.landing_zone_radius > inner_max.y()) {
    Fail("landing_zone", "must lie inside the house");
  }
  if (c.z() != 0.0) Fail("landing_zone.centre", "must be on the floor (z 0)");

  AddFacade(a, &a.solids);
  AddOtherWalls(a, &a.solids);
  return a;
}

Arena LoadArena(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ArenaError("arena: cannot read file '" + path + "'");
  std::stringstream text;
  text << in.rdbuf();
  try {
    return ParseArena(text.str());
  } catch (const ArenaError& e) {
    throw ArenaError(path + ": " + e.what());
  }
}

}  // namespace imav
