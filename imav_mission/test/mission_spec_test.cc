#include "imav_mission/mission_spec.h"

#include <gtest/gtest.h>

#include "imav_common/config_paths.h"

namespace imav::mission {
namespace {

const char* kMinimal = R"(
behaviours:
  - take_off: {}
  - find_facade: {}
  - align_with_entry: {}
  - cross_entry: {}
  - go_to_point_inside: {point: landing_zone_centre, altitude: 1.2}
  - land: {}
)";

std::string MissionPath() { return std::string(IMAV_MISSION_CONFIG_DIR) + "/mission.yaml"; }

TEST(MissionSpec, DefaultMissionFileLoads) {
  const Arena arena = LoadArena(DefaultArenaPath());
  const MissionSpec spec = LoadMissionSpec(MissionPath(), arena);
  EXPECT_EQ(spec.preferred_entry, "window");
  ASSERT_EQ(spec.behaviours.size(), 6u);
  EXPECT_EQ(spec.behaviours.front().type, BehaviourType::kTakeOff);
  EXPECT_EQ(spec.behaviours.back().type, BehaviourType::kLand);
  EXPECT_EQ(ValidateGains(spec.gains), "");
}

TEST(MissionSpec, PointsResolveByNameFromTheArena) {
  const Arena arena = LoadArena(DefaultArenaPath());
  const MissionSpec spec = ParseMissionSpec(kMinimal, arena);
  const Behaviour& inside = spec.behaviours[4];
  EXPECT_DOUBLE_EQ(inside.position.x(), arena.landing_zone_centre.x());
  EXPECT_DOUBLE_EQ(inside.position.y(), arena.landing_zone_centre.y());
  EXPECT_DOUBLE_EQ(inside.position.z(), 1.2);
  EXPECT_EQ(NamedPoint(arena, "window"), arena.window.OpeningCentre(arena.FacadeX()));
  EXPECT_EQ(NamedPoint(arena, "takeoff"), arena.points.at("takeoff"));
  EXPECT_THROW(NamedPoint(arena, "kitchen"), MissionSpecError);
}

void ExpectRefused(const std::string& yaml, const std::string& words) {
  const Arena arena = LoadArena(DefaultArenaPath());
  try {
    ParseMissionSpec(yaml, arena);
    ADD_FAILURE() << "accepted:\n" << yaml;
  } catch (const MissionSpecError& e) {
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

TEST(MissionSpec, BadFilesAreRefusedNamingTheKey) {
  ExpectRefused("[1, 2]", "<root>");
  ExpectRefused("behaviours: [{take_off: {}}, {land: {}}]\nspeling: 1", "speling");
  ExpectRefused("preferred_entry: chimney\nbehaviours: [{take_off: {}}, {land: {}}]", "preferred_entry");
  ExpectRefused("safety: {camera_timeout_s: -1}\nbehaviours: [{take_off: {}}, {land: {}}]", "camera_timeout_s");
  ExpectRefused("controller: {kp_z: abc}\nbehaviours: [{take_off: {}}, {land: {}}]", "kp_z");
  ExpectRefused("behaviours: [{take_off: {}}, {loop: {}}, {land: {}}]", "unknown behaviour");
  ExpectRefused("behaviours: [{take_off: {}}, {go_to_point: {point: kitchen}}, {land: {}}]", "kitchen");
  ExpectRefused("behaviours: [{take_off: {}}, {go_to_point: {point: takeoff, colour: 3}}, {land: {}}]", "colour");
  ExpectRefused("behaviours: [{take_off: {}}, {cross_entry: {}}, {land: {}}]", "must follow align_with_entry");
  ExpectRefused("behaviours: [{take_off: {}}, {align_with_entry: {}}, {land: {}}]", "followed by cross_entry");
  ExpectRefused("behaviours: [{take_off: {}}, {go_to_point_inside: {point: landing_zone_centre}}, {land: {}}]",
                "needs a cross_entry");
  ExpectRefused("behaviours: [{find_facade: {}}, {land: {}}]", "must be take_off");
  ExpectRefused("behaviours: [{take_off: {}}, {find_facade: {}}]", "must be land");
  ExpectRefused("behaviours: {take_off: {}}", "behaviours");
  ExpectRefused("behaviours: [{take_off: {}}, {land: {}}", "YAML");
}

TEST(MissionSpec, MissingFileIsAClearError) {
  const Arena arena = LoadArena(DefaultArenaPath());
  EXPECT_THROW(LoadMissionSpec("/nonexistent/mission.yaml", arena), MissionSpecError);
}

}  // namespace
}  // namespace imav::mission
