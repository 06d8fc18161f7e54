#include "imav_mission/result.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "imav_common/config_paths.h"

namespace imav::mission {
namespace {

TEST(Result, LandedInsideNeedsTheZoneTheHouseAndTheFloor) {
  const Arena arena = LoadArena(DefaultArenaPath());
  const Eigen::Vector3d c = arena.landing_zone_centre;
  const double r = arena.landing_zone_radius;
  EXPECT_TRUE(LandedInside(arena, c));
  EXPECT_TRUE(LandedInside(arena, c + Eigen::Vector3d(0.9 * r, 0, 0.05)));
  EXPECT_FALSE(LandedInside(arena, c + Eigen::Vector3d(0, 1.1 * r, 0)));
  EXPECT_FALSE(LandedInside(arena, c + Eigen::Vector3d(0, 0, 1.0)));  // still flying
  EXPECT_FALSE(LandedInside(arena, Eigen::Vector3d(arena.FacadeX() - 1.0, c.y(), 0)));
}

TEST(Result, JsonHasTheAgreedKeys) {
  const Arena arena = LoadArena(DefaultArenaPath());
  const MissionSpec spec = LoadMissionSpec(std::string(IMAV_MISSION_CONFIG_DIR) + "/mission.yaml", arena);
  StateMachine mission(spec, arena, DroneLimits{});
  mission.Step(Observation{});
  FinalTruth truth;
  Result result = Evaluate(mission, arena, truth);
  result.sim_time_s = 10.0;
  result.wall_time_s = 0.5;
  const nlohmann::json j = nlohmann::json::parse(ToJson(result));
  for (const char* key : {"success", "reason", "entry", "landed_inside", "collisions", "sim_time_s", "wall_time_s",
                          "decisions", "real_time_factor", "command_digest", "answers"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_FALSE(j["success"].get<bool>());
  EXPECT_TRUE(j["entry"].is_null());
  EXPECT_EQ(j["reason"], "unfinished");
  EXPECT_DOUBLE_EQ(j["real_time_factor"].get<double>(), 20.0);
  ASSERT_GE(j["decisions"].size(), 1u);
  EXPECT_EQ(j["decisions"][0]["state"], "take_off");
  EXPECT_EQ(j["command_digest"], "0000000000000000");
  result.command_digest = 0xcbf29ce484222325ULL;
  result.answers = 750;
  const nlohmann::json k = nlohmann::json::parse(ToJson(result));
  EXPECT_EQ(k["command_digest"], "cbf29ce484222325");
  EXPECT_EQ(k["answers"].get<uint64_t>(), 750u);
}

}  // namespace
}  // namespace imav::mission
