#include "imav_driver/safety_gate.h"

#include <cmath>
#include <sstream>

#include "imav_driver/navdata_adapter.h"

namespace imav::driver {

std::string ValidateOptions(const SafetyOptions& o) {
  const std::pair<const char*, double> positive[] = {{"watchdog_s", o.watchdog_s}, {"hover_s", o.hover_s},
                                                     {"manual_timeout_s", o.manual_timeout_s},
                                                     {"land_repeat_s", o.land_repeat_s}};
  for (const auto& [name, v] : positive) {
    if (!(std::isfinite(v) && v > 0.0)) return std::string(name) + " must be finite and > 0";
  }
  if (!(std::isfinite(o.battery_floor) && o.battery_floor >= 0.0 && o.battery_floor < 100.0)) {
    return "battery_floor must be in [0, 100) percent";
  }
  if (!(std::isfinite(o.fence_margin) && o.fence_margin >= 0.0)) return "fence_margin must be finite and >= 0";
  return "";
}

bool Geofence::Contains(const Eigen::Vector3d& p) const {
  return p.allFinite() && (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
}

Geofence GeofenceFromArena(const Arena& arena, double margin) {
  Eigen::Vector3d takeoff = Eigen::Vector3d::Zero();
  const auto it = arena.points.find("takeoff");
  if (it != arena.points.end()) takeoff = it->second;
  Geofence f;
  f.min = Eigen::Vector3d(std::min(takeoff.x(), arena.house.min.x()) - margin,
                          std::min(takeoff.y(), arena.house.min.y()) - margin, -margin);
  f.max = Eigen::Vector3d(arena.house.max.x() - arena.wall_thickness, std::max(takeoff.y(), arena.house.max.y()) + margin,
                          arena.house.max.z());
  return f;
}

std::string CheckCalibration(const Calibration& c, int image_width, int image_height) {
  const double values[] = {c.fx, c.fy, c.cx, c.cy};
  for (double v : values) {
    if (!std::isfinite(v)) return "camera_info's intrinsics are not finite";
  }
  if (!(c.fx > 0.0 && c.fy > 0.0)) return "camera_info carries no calibration (fx, fy not set)";
  std::ostringstream s;
  if (c.width != image_width || c.height != image_height) {
    s << "camera_info is for " << c.width << "x" << c.height << " images, the stream's are " << image_width << "x"
      << image_height;
    return s.str();
  }
  if (!(c.cx > 0.0 && c.cx < c.width && c.cy > 0.0 && c.cy < c.height)) {
    s << "principal point (" << c.cx << ", " << c.cy << ") lies outside the " << c.width << "x" << c.height << " image";
    return s.str();
  }
  return "";
}

const char* SafetyModeName(SafetyMode mode) {
  switch (mode) {
    case SafetyMode::kAutonomous: return "autonomous";
    case SafetyMode::kHold: return "hold";
    case SafetyMode::kFailsafe: return "failsafe";
    case SafetyMode::kManual: return "manual";
  }
  return "?";
}

SafetyGate::SafetyGate(const SafetyOptions& options, const Geofence& fence) : options_(options), fence_(fence) {}

bool SafetyGate::InFlight() const { return have_navdata_ && driver::InFlight(state_); }

bool SafetyGate::Fresh(double t) const {
  return t - last_navdata_ <= options_.watchdog_s && t - last_image_ <= options_.watchdog_s;
}

void SafetyGate::Navdata(double t, uint32_t driver_state, double battery_percent) {
  have_navdata_ = true;
  state_ = driver_state;
  battery_ = battery_percent;
  last_navdata_ = t;
}

void SafetyGate::Image(double t) { last_image_ = t; }
void SafetyGate::Calibrated(const std::string& check) { calibration_ = check; }

void SafetyGate::Position(double /*t*/, const Eigen::Vector3d& p_world) {
  have_position_ = true;
  outside_ = !fence_.Contains(p_world);
}

std::optional<Command> SafetyGate::Autonomy(double /*t*/, const Command& command) {
  if (mode_ != SafetyMode::kAutonomous) return std::nullopt;
  return command;
}

bool SafetyGate::Takeoff(double t) {
  std::ostringstream why;
  if (mode_ != SafetyMode::kAutonomous) why << "mode " << SafetyModeName(mode_) << " (" << reason_ << ")";
  else if (!calibration_.empty()) why << "camera calibration check failed: " << calibration_;
  else if (!Fresh(t)) why << "no fresh images and navdata";
  else if (!have_position_) why << "no estimate yet (the EKF starts at rest on the ground)";
  else if (InFlight()) why << "already in the air";
  else if (battery_ < options_.battery_floor) why << "battery " << battery_ << " % below the floor " << options_.battery_floor << " %";
  if (why.str().empty()) return true;
  if (mode_ == SafetyMode::kAutonomous) reason_ = "take-off refused: " + why.str();
  return false;
}

bool SafetyGate::Land(double /*t*/) { return mode_ != SafetyMode::kManual; }

Command SafetyGate::Manual(double t, const Command& command) {
  if (mode_ != SafetyMode::kManual) reason_ = "manual override (release with the service)";
  mode_ = SafetyMode::kManual;
  last_manual_ = t;
  return command;
}

bool SafetyGate::Release(std::string* message) {
  if (mode_ != SafetyMode::kManual) {
    *message = std::string("not under manual control (") + SafetyModeName(mode_) + ")";
    return false;
  }
  mode_ = SafetyMode::kAutonomous;
  reason_ = "released to autonomy";
  *message = reason_;
  return true;
}

bool SafetyGate::Reset(double t, std::string* message) {
  if (!have_navdata_ || t - last_navdata_ > options_.watchdog_s) {
    *message = "ardrone/reset refused: no fresh navdata to tell that the drone is on the ground";
    return false;
  }
  if (InFlight()) {
    *message = "ardrone/reset refused: the drone is in the air (navdata state " + std::to_string(state_) + ")";
    return false;
  }
  *message = "ardrone/reset sent (navdata state " + std::to_string(state_) + ")";
  return true;
}

void SafetyGate::Trip(double t, const std::string& reason, Actions* actions) {
  mode_ = SafetyMode::kFailsafe;
  reason_ = reason;
  actions->command = Command{};
  actions->land = true;
  last_land_ = t;
}

SafetyGate::Actions SafetyGate::Tick(double t) {
  Actions a;
  if (mode_ == SafetyMode::kManual) {
    if (t - last_manual_ > options_.manual_timeout_s) a.command = Command{};  // a silent stick: hover
    return a;
  }
  if (mode_ == SafetyMode::kFailsafe) {
    a.command = Command{};
    if (InFlight() && t - last_land_ >= options_.land_repeat_s) {
      a.land = true;
      last_land_ = t;
    }
    return a;  // latched: only a new gate (the nodelet's ~reset) flies again
  }
  if (!InFlight()) {
    if (mode_ == SafetyMode::kHold) mode_ = SafetyMode::kAutonomous;
    return a;
  }
  if (outside_) {
    Trip(t, "geofence: the estimate left the arena's fence", &a);
    return a;
  }
  if (battery_ < options_.battery_floor) {
    std::ostringstream s;
    s << "battery: " << battery_ << " % below the floor " << options_.battery_floor << " %";
    Trip(t, s.str(), &a);
    return a;
  }
  if (!Fresh(t)) {
    if (mode_ != SafetyMode::kHold) {
      mode_ = SafetyMode::kHold;
      hold_since_ = t;
      reason_ = t - last_image_ > options_.watchdog_s ? "watchdog: no image" : "watchdog: no navdata";
    }
    if (t - hold_since_ >= options_.hover_s) {
      Trip(t, reason_ + ", landing", &a);
      return a;
    }
    a.command = Command{};
    return a;
  }
  if (mode_ == SafetyMode::kHold) {
    mode_ = SafetyMode::kAutonomous;
    reason_ = "streams back: autonomous again";
  }
  return a;
}

}  // namespace imav::driver
