// A mission as a YAML file describes it (config/mission.yaml): Aerostack-style behaviours run in
// order, the safety thresholds, and the controller's gains. Points are named, never given as
// coordinates: "takeoff" (and any other arena point), "landing_zone_centre", "door", "window"
// (opening centres), all resolved against the shared arena.
#pragma once

#include <Eigen/Core>
#include <stdexcept>
#include <string>
#include <vector>

#include "imav_common/arena.h"
#include "imav_mission/controller.h"

namespace imav::mission {

class MissionSpecError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class BehaviourType { kTakeOff, kFindFacade, kGoToPoint, kAlignWithEntry, kCrossEntry, kGoToPointInside, kLand };

const char* BehaviourName(BehaviourType type);

struct Behaviour {
  BehaviourType type = BehaviourType::kLand;
  std::string point;                                 // go_to_point(_inside): the named point
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // that point, resolved (z from `altitude`)
  double altitude = 1.5;     // m: flight altitude of go_to_point(_inside)
  double distance = 3.0;     // m: align_with_entry, how far in front of the façade
  double door_distance = -1.0;    // m: the same for the door (< 0: `distance`); the door's frame is
  double window_distance = -1.0;  // taller, so it needs more distance to stay whole in the view
  double speed = 0.4;        // m/s: cross_entry and go_to legs, the most horizontal speed
  double beyond = 1.0;       // m: cross_entry ends this far past the wall's inner face
  double tolerance = 0.15;   // m: a point counts as reached within this distance
  double yaw_deg = 0.0;      // world yaw to hold (0 faces the façade, +x)
  double timeout_s = 30.0;   // the behaviour gives up (and the mission lands) after this long
};

struct Safety {
  double mission_timeout_s = 120.0;   // sim seconds from the first tick; then land
  double landmark_lost_s = 1.0;       // no landmark for this long: lost
  double search_timeout_s = 15.0;     // hold and search at most this long, then land
  double camera_timeout_s = 1.5;      // no image for this long: the stream stopped
  double hover_before_land_s = 2.0;   // emergency: hover this long, then land
  double recover_s = 1.0;             // the EKF running again this long (before the entry): resume
  int max_recoveries = 2;             // ... at most this many times in a mission
  double sigma_factor = 3.0;          // sigma_factor * position sigma must fit in the clearance
  double drone_half_width = 0.26;     // m: the indoor hull's half span
  double drone_half_height = 0.08;    // m
  double settle_s = 0.5;              // aligned and healthy this long before crossing
  double align_speed_tolerance = 0.15;  // m/s
  double align_yaw_tolerance_deg = 5.0;
  double search_yaw_rate = 0.15;      // fraction of the yaw limit while sweeping for the façade
  double search_backoff = 1.0;        // m: hold_search backs away from the façade by this much
};

// align_with_entry's distance for `entry`.
double AlignDistance(const Behaviour& align, const std::string& entry);

struct MissionSpec {
  std::string preferred_entry = "window";  // "window" or "door"
  Safety safety;
  ControllerGains gains;
  std::vector<Behaviour> behaviours;
};

MissionSpec ParseMissionSpec(const std::string& yaml_text, const Arena& arena);  // throws MissionSpecError
MissionSpec LoadMissionSpec(const std::string& path, const Arena& arena);         // throws MissionSpecError

// A named point of the arena ("takeoff", "landing_zone_centre", "door", "window"); throws if unknown.
Eigen::Vector3d NamedPoint(const Arena& arena, const std::string& name);

}  // namespace imav::mission
