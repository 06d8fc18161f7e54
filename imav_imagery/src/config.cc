#include "imav_imagery/config.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <sstream>

namespace imav::imagery {
namespace {

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError("cannot read " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

YAML::Node Load(const std::string& text) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(std::string("not YAML: ") + e.what());
  }
}

YAML::Node At(const YAML::Node& node, const std::string& key) {
  if (!node.IsMap() || !node[key]) throw ConfigError("missing key '" + key + "'");
  return node[key];
}

double Num(const YAML::Node& node, const std::string& what) {
  try {
    const double v = node.as<double>();
    if (!std::isfinite(v)) throw ConfigError(what + " is not finite");
    return v;
  } catch (const YAML::Exception&) {
    throw ConfigError(what + " is not a number");
  }
}

std::vector<double> Nums(const YAML::Node& node, const std::string& what, size_t n) {
  if (!node.IsSequence() || node.size() != n) throw ConfigError(what + " must hold " + std::to_string(n) + " numbers");
  std::vector<double> out;
  for (size_t i = 0; i < n; ++i) out.push_back(Num(node[i], what));
  return out;
}

Eigen::Vector3d Vec3(const YAML::Node& node, const std::string& what) {
  const auto v = Nums(node, what, 3);
  return {v[0], v[1], v[2]};
}

}  // namespace

CameraSpec ParseCameraYaml(const std::string& text) {
  const YAML::Node root = Load(text);
  CameraSpec c;
  c.width = static_cast<int>(Num(At(root, "image_width"), "image_width"));
  c.height = static_cast<int>(Num(At(root, "image_height"), "image_height"));
  if (c.width < 16 || c.height < 16) throw ConfigError("image size too small");
  const auto k = Nums(At(At(root, "camera_matrix"), "data"), "camera_matrix.data", 9);
  if (k[1] != 0.0 || k[3] != 0.0 || k[6] != 0.0 || k[7] != 0.0 || k[8] != 1.0) {
    throw ConfigError("camera_matrix must be [fx 0 cx; 0 fy cy; 0 0 1]");
  }
  c.fx = k[0], c.cx = k[2], c.fy = k[4], c.cy = k[5];
  if (!(c.fx > 0.0 && c.fy > 0.0)) throw ConfigError("focal lengths must be positive");
  const std::string model = At(root, "distortion_model").as<std::string>();
  const YAML::Node d = At(At(root, "distortion_coefficients"), "data");
  if (model != "plumb_bob") throw ConfigError("distortion_model must be plumb_bob, not " + model);
  if (!d.IsSequence() || (d.size() != 5 && d.size() != 4)) throw ConfigError("plumb_bob needs 4 or 5 coefficients");
  for (size_t i = 0; i < d.size(); ++i) c.dist[i] = Num(d[i], "distortion_coefficients.data");
  return c;
}

CameraSpec ReadCameraYaml(const std::string& path) { return ParseCameraYaml(Slurp(path)); }

CameraSpec ScaleCamera(const CameraSpec& camera, int width, int height) {
  const double sx = static_cast<double>(width) / camera.width, sy = static_cast<double>(height) / camera.height;
  if (std::abs(sx - sy) > 1e-9) throw ConfigError("ScaleCamera: the aspect ratio must stay the same");
  CameraSpec c = camera;
  c.width = width, c.height = height;
  c.fx *= sx, c.fy *= sy;
  c.cx = (camera.cx + 0.5) * sx - 0.5;
  c.cy = (camera.cy + 0.5) * sy - 0.5;
  return c;
}

const FrameSpec& ArenaSpec::Frame(const std::string& id) const {
  for (const FrameSpec& f : frames) {
    if (f.id == id) return f;
  }
  throw ConfigError("no frame '" + id + "'");
}

ArenaSpec ParseArenaYaml(const std::string& text) {
  const YAML::Node root = Load(text);
  ArenaSpec a;
  const YAML::Node house = At(root, "house");
  const auto mn = Nums(At(house, "min"), "house.min", 3), mx = Nums(At(house, "max"), "house.max", 3);
  a.facade_x = mn[0], a.house_x1 = mx[0], a.house_y0 = mn[1], a.house_y1 = mx[1], a.house_height = mx[2];
  a.wall_thickness = Num(At(house, "wall_thickness"), "house.wall_thickness");
  a.wall_colour = Vec3(At(house, "wall_colour"), "house.wall_colour");
  a.interior_colour = Vec3(At(house, "interior_colour"), "house.interior_colour");
  a.ground_colour = Vec3(At(At(root, "ground"), "colour"), "ground.colour");
  a.sky_colour = Vec3(At(root, "sky_colour"), "sky_colour");
  const YAML::Node entries = At(root, "entries");
  for (const char* id : {"door", "window"}) {
    const YAML::Node e = At(entries, id);
    FrameSpec f;
    f.id = id;
    const double cy = Num(At(e, "centre_y"), "centre_y"), w = Num(At(e, "width"), "width");
    f.z0 = Num(At(e, "bottom_z"), "bottom_z");
    f.z1 = f.z0 + Num(At(e, "height"), "height");
    f.y0 = cy - 0.5 * w, f.y1 = cy + 0.5 * w;
    f.bar = Num(At(e, "frame_bar"), "frame_bar");
    f.colour = Vec3(At(e, "colour"), "colour");
    const YAML::Node sides = At(e, "frame_sides");
    if (!sides.IsSequence()) throw ConfigError(std::string(id) + ".frame_sides must be a list");
    for (const auto& s : sides) {
      const std::string side = s.as<std::string>();
      if (side == "left") f.left = true;
      else if (side == "top") f.top = true;
      else if (side == "right") f.right = true;
      else if (side == "bottom") f.bottom = true;
      else throw ConfigError("unknown frame side '" + side + "'");
    }
    // Seen from outside (looking along +x), left is +y and up is +z.
    const double yl = f.y1 + (f.left ? f.bar : 0.0), yr = f.y0 - (f.right ? f.bar : 0.0);
    const double zt = f.z1 + (f.top ? f.bar : 0.0), zb = f.z0 - (f.bottom ? f.bar : 0.0);
    const double x = a.facade_x;
    f.outer = {Eigen::Vector3d(x, yl, zt), Eigen::Vector3d(x, yr, zt), Eigen::Vector3d(x, yr, zb), Eigen::Vector3d(x, yl, zb)};
    f.inner = {Eigen::Vector3d(x, f.y1, f.z1), Eigen::Vector3d(x, f.y0, f.z1), Eigen::Vector3d(x, f.y0, f.z0),
               Eigen::Vector3d(x, f.y1, f.z0)};
    a.frames.push_back(f);
  }
  return a;
}

ArenaSpec ReadArenaYaml(const std::string& path) { return ParseArenaYaml(Slurp(path)); }

}  // namespace imav::imagery
