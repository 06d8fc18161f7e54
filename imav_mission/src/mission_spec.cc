#include "imav_mission/mission_spec.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

namespace imav::mission {
namespace {

[[noreturn]] void Fail(const std::string& key, const std::string& problem) {
  throw MissionSpecError("mission: '" + key + "': " + problem);
}

// Reads the keys of one mapping into typed fields; refuses keys nobody reads.
class Fields {
 public:
  Fields(const YAML::Node& node, std::string key) : node_(node), key_(std::move(key)) {
    if (node_ && !node_.IsNull() && !node_.IsMap()) Fail(key_, "must be a mapping");
  }
  // Call after reading every field: a key nobody read is a typo, refused.
  void Finish() const {
    if (!node_ || !node_.IsMap()) return;
    for (const auto& kv : node_) {
      const std::string name = kv.first.as<std::string>();
      if (!read_.count(name)) Fail(key_ + "." + name, "unknown key");
    }
  }
  // False when the key is absent (the value keeps its default).
  bool Number(const std::string& name, double* value, double min = -1e300) {
    read_.insert(name);
    if (!node_ || !node_.IsMap() || !node_[name]) return false;
    try {
      *value = node_[name].as<double>();
    } catch (const YAML::Exception&) {
      Fail(key_ + "." + name, "must be a number");
    }
    if (!std::isfinite(*value)) Fail(key_ + "." + name, "must be finite");
    if (*value < min) Fail(key_ + "." + name, "must be >= " + std::to_string(min));
    return true;
  }
  void Positive(const std::string& name, double* value) {
    if (Number(name, value) && *value <= 0.0) Fail(key_ + "." + name, "must be > 0");
  }
  void Text(const std::string& name, std::string* value) {
    read_.insert(name);
    if (!node_ || !node_.IsMap() || !node_[name]) return;
    if (!node_[name].IsScalar()) Fail(key_ + "." + name, "must be a string");
    *value = node_[name].as<std::string>();
  }
  void Skip(const std::string& name) { read_.insert(name); }

 private:
  YAML::Node node_;
  std::string key_;
  std::set<std::string> read_;
};

const std::map<std::string, BehaviourType>& Types() {
  static const std::map<std::string, BehaviourType> types = {
      {"take_off", BehaviourType::kTakeOff},
      {"find_facade", BehaviourType::kFindFacade},
      {"go_to_point", BehaviourType::kGoToPoint},
      {"align_with_entry", BehaviourType::kAlignWithEntry},
      {"cross_entry", BehaviourType::kCrossEntry},
      {"go_to_point_inside", BehaviourType::kGoToPointInside},
      {"land", BehaviourType::kLand}};
  return types;
}

Behaviour ParseBehaviour(const YAML::Node& item, const std::string& key, const Arena& arena) {
  if (!item.IsMap() || item.size() != 1) Fail(key, "must be a mapping with one key, the behaviour's type");
  const std::string type_name = item.begin()->first.as<std::string>();
  const auto type = Types().find(type_name);
  if (type == Types().end()) Fail(key, "unknown behaviour '" + type_name + "'");
  Behaviour b;
  b.type = type->second;
  const std::string bkey = key + "." + type_name;
  Fields f(item.begin()->second, bkey);
  f.Positive("timeout_s", &b.timeout_s);
  switch (b.type) {
    case BehaviourType::kTakeOff:
    case BehaviourType::kLand:
      break;
    case BehaviourType::kFindFacade:
      f.Number("yaw_deg", &b.yaw_deg);
      break;
    case BehaviourType::kGoToPoint:
    case BehaviourType::kGoToPointInside:
      f.Text("point", &b.point);
      f.Positive("altitude", &b.altitude);
      f.Positive("speed", &b.speed);
      f.Positive("tolerance", &b.tolerance);
      f.Number("yaw_deg", &b.yaw_deg);
      if (b.point.empty()) Fail(bkey + ".point", "missing: name an arena point");
      try {
        b.position = NamedPoint(arena, b.point);
      } catch (const MissionSpecError& e) {
        Fail(bkey + ".point", e.what());
      }
      b.position.z() = b.altitude;
      break;
    case BehaviourType::kAlignWithEntry:
      f.Positive("distance", &b.distance);
      f.Positive("door_distance", &b.door_distance);
      f.Positive("window_distance", &b.window_distance);
      f.Positive("speed", &b.speed);
      f.Positive("tolerance", &b.tolerance);
      break;
    case BehaviourType::kCrossEntry:
      f.Positive("speed", &b.speed);
      f.Positive("beyond", &b.beyond);
      break;
  }
  f.Finish();
  return b;
}

// The order the behaviours make sense in: take off first, land last, cross once after aligning.
void CheckOrder(const std::vector<Behaviour>& behaviours) {
  if (behaviours.size() < 2) Fail("behaviours", "needs at least take_off and land");
  if (behaviours.front().type != BehaviourType::kTakeOff) Fail("behaviours[0]", "must be take_off");
  if (behaviours.back().type != BehaviourType::kLand) Fail("behaviours", "the last one must be land");
  bool crossed = false;
  for (size_t i = 1; i + 1 < behaviours.size(); ++i) {
    const std::string key = "behaviours[" + std::to_string(i) + "]";
    const BehaviourType t = behaviours[i].type;
    if (t == BehaviourType::kTakeOff || t == BehaviourType::kLand) Fail(key, "take_off/land only first/last");
    if (t == BehaviourType::kCrossEntry) {
      if (crossed) Fail(key, "the mission crosses one entry only");
      if (behaviours[i - 1].type != BehaviourType::kAlignWithEntry) Fail(key, "cross_entry must follow align_with_entry");
      crossed = true;
    }
    if (t == BehaviourType::kAlignWithEntry && (i + 1 >= behaviours.size() || behaviours[i + 1].type != BehaviourType::kCrossEntry)) {
      Fail(key, "align_with_entry must be followed by cross_entry");
    }
    if (t == BehaviourType::kGoToPointInside && !crossed) Fail(key, "go_to_point_inside needs a cross_entry before it");
    if ((t == BehaviourType::kGoToPoint || t == BehaviourType::kFindFacade) && crossed) {
      Fail(key, std::string(BehaviourName(t)) + " is an outside behaviour: it must come before cross_entry");
    }
  }
}

}  // namespace

double AlignDistance(const Behaviour& align, const std::string& entry) {
  const double specific = entry == "door" ? align.door_distance : entry == "window" ? align.window_distance : -1.0;
  return specific > 0.0 ? specific : align.distance;
}

const char* BehaviourName(BehaviourType type) {
  for (const auto& [name, t] : Types()) {
    if (t == type) return name.c_str();
  }
  return "?";
}

Eigen::Vector3d NamedPoint(const Arena& arena, const std::string& name) {
  if (name == "landing_zone_centre") return arena.landing_zone_centre;
  if (name == "door" || name == "window") return arena.LandmarkById(name).OpeningCentre(arena.FacadeX());
  const auto p = arena.points.find(name);
  if (p != arena.points.end()) return p->second;
  std::string known = "landing_zone_centre, door, window";
  for (const auto& kv : arena.points) known += ", " + kv.first;
  throw MissionSpecError("unknown point '" + name + "' (the arena names: " + known + ")");
}

MissionSpec ParseMissionSpec(const std::string& yaml_text, const Arena& arena) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw MissionSpecError(std::string("mission: not valid YAML: ") + e.what());
  }
  if (!root.IsMap()) Fail("<root>", "must be a mapping");
  MissionSpec spec;
  Fields top(root, "<root>");
  top.Text("preferred_entry", &spec.preferred_entry);
  if (spec.preferred_entry != "window" && spec.preferred_entry != "door") {
    Fail("preferred_entry", "must be window or door, got '" + spec.preferred_entry + "'");
  }
  {
    Safety& s = spec.safety;
    Fields f(root["safety"], "safety");
    top.Skip("safety");
    f.Positive("mission_timeout_s", &s.mission_timeout_s);
    f.Positive("landmark_lost_s", &s.landmark_lost_s);
    f.Positive("search_timeout_s", &s.search_timeout_s);
    f.Positive("camera_timeout_s", &s.camera_timeout_s);
    f.Number("hover_before_land_s", &s.hover_before_land_s, 0.0);
    f.Positive("recover_s", &s.recover_s);
    double max_recoveries = s.max_recoveries;
    f.Number("max_recoveries", &max_recoveries, 0.0);
    if (max_recoveries != std::floor(max_recoveries) || max_recoveries > 100) Fail("safety.max_recoveries", "must be a whole number in [0, 100]");
    s.max_recoveries = static_cast<int>(max_recoveries);
    f.Positive("sigma_factor", &s.sigma_factor);
    f.Positive("drone_half_width", &s.drone_half_width);
    f.Positive("drone_half_height", &s.drone_half_height);
    f.Number("settle_s", &s.settle_s, 0.0);
    f.Positive("align_speed_tolerance", &s.align_speed_tolerance);
    f.Positive("align_yaw_tolerance_deg", &s.align_yaw_tolerance_deg);
    f.Positive("search_yaw_rate", &s.search_yaw_rate);
    f.Number("search_backoff", &s.search_backoff, 0.0);
    if (s.search_yaw_rate > 1.0) Fail("safety.search_yaw_rate", "is a fraction of the yaw limit: at most 1");
    f.Finish();
  }
  {
    ControllerGains& g = spec.gains;
    Fields f(root["controller"], "controller");
    top.Skip("controller");
    f.Positive("kp_pos_xy", &g.kp_pos_xy);
    f.Positive("kp_vel_xy", &g.kp_vel_xy);
    f.Number("ki_vel_xy", &g.ki_vel_xy, 0.0);
    f.Number("integral_limit", &g.integral_limit, 0.0);
    f.Number("drag_ff", &g.drag_ff, 0.0);
    f.Positive("max_speed_xy", &g.max_speed_xy);
    f.Positive("max_accel_xy", &g.max_accel_xy);
    f.Positive("kp_z", &g.kp_z);
    f.Positive("max_speed_z", &g.max_speed_z);
    f.Positive("kp_yaw", &g.kp_yaw);
    f.Positive("max_yaw_rate", &g.max_yaw_rate);
    f.Finish();
  }
  top.Skip("behaviours");
  const YAML::Node list = root["behaviours"];
  if (!list || !list.IsSequence()) Fail("behaviours", "missing, or not a list");
  for (size_t i = 0; i < list.size(); ++i) {
    spec.behaviours.push_back(ParseBehaviour(list[i], "behaviours[" + std::to_string(i) + "]", arena));
  }
  top.Finish();
  CheckOrder(spec.behaviours);
  return spec;
}

MissionSpec LoadMissionSpec(const std::string& path, const Arena& arena) {
  std::ifstream in(path);
  if (!in) throw MissionSpecError("mission: cannot read '" + path + "'");
  std::stringstream text;
  text << in.rdbuf();
  return ParseMissionSpec(text.str(), arena);
}

}  // namespace imav::mission
