// The mission's verdict, judged on GROUND TRUTH at the end (never on the estimate it flew on),
// and its JSON form: {"success", "reason", "entry", "landed_inside", "collisions", "sim_time_s",
// "wall_time_s", "command_digest", "answers", "decisions": [{"t", "state", "text"}], ...}.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "imav_common/arena.h"
#include "imav_mission/state_machine.h"

namespace imav::mission {

struct Result {
  bool success = false;
  std::string reason;     // "completed" or what went wrong
  std::string entry;      // "" = none chosen (null in JSON)
  bool crossed = false;
  bool landed_inside = false;
  int collisions = 0;
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  bool have_ground_truth = false;
  Eigen::Vector3d final_position = Eigen::Vector3d::Zero();  // ground truth, world
  std::string pose_source;
  // FNV-1a over every command the mission answered a tick with, and how many: with lockstep a seed
  // gives the same digest on every run (the mission also logs it when it ends).
  uint64_t command_digest = 0;
  uint64_t answers = 0;
  std::vector<Decision> decisions;
};

struct FinalTruth {
  bool valid = false;                                  // a ground-truth pose was received
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // world
  int collisions = 0;
};

// On the floor inside the landing zone's circle, inside the house.
bool LandedInside(const Arena& arena, const Eigen::Vector3d& position);

// success = the mission completed, crossed its entry, no collision, landed inside (ground truth).
Result Evaluate(const StateMachine& mission, const Arena& arena, const FinalTruth& truth);

std::string ToJson(const Result& result);

}  // namespace imav::mission
