#include "imav_mission/result.h"

#include <cstdio>
#include <nlohmann/json.hpp>

namespace imav::mission {
namespace {
constexpr double kOnFloor = 0.25;  // m: body height above the floor that still counts as landed
}

bool LandedInside(const Arena& arena, const Eigen::Vector3d& p) {
  const Box& h = arena.house;
  const bool in_house = p.x() > h.min.x() + arena.wall_thickness && p.x() < h.max.x() - arena.wall_thickness &&
                        p.y() > h.min.y() + arena.wall_thickness && p.y() < h.max.y() - arena.wall_thickness;
  const bool in_zone = (p - arena.landing_zone_centre).head<2>().norm() <= arena.landing_zone_radius;
  return in_house && in_zone && p.z() - arena.landing_zone_centre.z() < kOnFloor;
}

Result Evaluate(const StateMachine& mission, const Arena& arena, const FinalTruth& truth) {
  Result r;
  r.entry = mission.entry();
  r.crossed = mission.crossed();
  r.collisions = truth.collisions;
  r.have_ground_truth = truth.valid;
  r.final_position = truth.position;
  r.landed_inside = truth.valid && LandedInside(arena, truth.position);
  r.decisions = mission.decisions();
  r.reason = mission.reason().empty() ? "unfinished" : mission.reason();
  if (r.reason == "completed") {
    if (!truth.valid) r.reason = "no_ground_truth";
    else if (r.collisions > 0) r.reason = "collision";
    else if (!r.crossed) r.reason = "not_crossed";
    else if (!r.landed_inside) r.reason = "landed_outside";
  }
  r.success = r.reason == "completed";
  return r;
}

std::string ToJson(const Result& r) {
  nlohmann::json j;
  j["success"] = r.success;
  j["reason"] = r.reason;
  j["entry"] = r.entry.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.entry);
  j["crossed"] = r.crossed;
  j["landed_inside"] = r.landed_inside;
  j["collisions"] = r.collisions;
  j["sim_time_s"] = r.sim_time_s;
  j["wall_time_s"] = r.wall_time_s;
  j["real_time_factor"] = r.wall_time_s > 0.0 ? r.sim_time_s / r.wall_time_s : 0.0;
  j["pose_source"] = r.pose_source;
  char digest[17];
  std::snprintf(digest, sizeof(digest), "%016llx", static_cast<unsigned long long>(r.command_digest));
  j["command_digest"] = digest;  // hex, as the log prints it: JSON numbers lose 64-bit integers in many readers
  j["answers"] = r.answers;
  j["final_position"] = r.have_ground_truth ? nlohmann::json({r.final_position.x(), r.final_position.y(), r.final_position.z()})
                                            : nlohmann::json(nullptr);
  nlohmann::json decisions = nlohmann::json::array();
  for (const Decision& d : r.decisions) decisions.push_back({{"t", d.t}, {"state", d.state}, {"text", d.text}});
  j["decisions"] = decisions;
  return j.dump(2);
}

}  // namespace imav::mission
