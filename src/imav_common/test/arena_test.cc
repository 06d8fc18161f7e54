#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "imav_common/arena.h"
#include "imav_common/config_paths.h"

namespace imav {
namespace {

std::string ShippedArenaText() {
  std::ifstream in(DefaultArenaPath());
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Replaces the first occurrence of `from` in the shipped file; fails the test if it is absent.
std::string Edited(const std::string& from, const std::string& to) {
  std::string text = ShippedArenaText();
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

void ExpectRefused(const std::string& text, const std::string& expected_in_message) {
  try {
    ParseArena(text);
    ADD_FAILURE() << "accepted an arena that should fail with '" << expected_in_message << "'";
  } catch (const ArenaError& e) {
    EXPECT_NE(std::string(e.what()).find(expected_in_message), std::string::npos) << e.what();
  }
}

TEST(Arena, ShippedFileLoads) {
  const Arena a = LoadArena(DefaultArenaPath());
  EXPECT_EQ(a.world_frame, "world");
  EXPECT_DOUBLE_EQ(a.FacadeX(), 10.0);
  // Door: 0.9 x 2.0 opening centred at y = 2, bars 0.1 on left, top, right; bottom corners on the floor.
  const auto& d = a.door.outer_corners;
  EXPECT_TRUE(d[kTopLeft].isApprox(Eigen::Vector3d(10.0, 2.55, 2.1)));
  EXPECT_TRUE(d[kTopRight].isApprox(Eigen::Vector3d(10.0, 1.45, 2.1)));
  EXPECT_TRUE(d[kBottomRight].isApprox(Eigen::Vector3d(10.0, 1.45, 0.0)));
  EXPECT_TRUE(d[kBottomLeft].isApprox(Eigen::Vector3d(10.0, 2.55, 0.0)));
  EXPECT_EQ(a.door.bars.size(), 3u);
  // Window: 1 x 1 opening, sill at 1 m, framed on four sides.
  const auto& w = a.window.outer_corners;
  EXPECT_TRUE(w[kTopLeft].isApprox(Eigen::Vector3d(10.0, -0.9, 2.1)));
  EXPECT_TRUE(w[kBottomRight].isApprox(Eigen::Vector3d(10.0, -2.1, 0.9)));
  EXPECT_EQ(a.window.bars.size(), 4u);
  EXPECT_TRUE(a.points.at("takeoff").isZero());
  EXPECT_EQ(&a.LandmarkById("window"), &a.window);
  EXPECT_THROW(a.LandmarkById("chimney"), ArenaError);
}

// Points strictly inside each opening must be free; points in the wall beside them must be solid.
bool InsideAnySolid(const Arena& a, const Eigen::Vector3d& p) {
  for (const Box& b : a.solids) {
    if ((p.array() > b.min.array()).all() && (p.array() < b.max.array()).all()) return true;
  }
  return false;
}

TEST(Arena, OpeningsArePassableAndWallsSolid) {
  const Arena a = LoadArena(DefaultArenaPath());
  const double xm = a.FacadeX() + a.wall_thickness / 2;
  for (const Landmark* lm : a.Landmarks()) {
    const FacadeRect& o = lm->opening;
    for (double fy : {0.05, 0.5, 0.95}) {
      for (double fz : {0.05, 0.5, 0.95}) {
        const Eigen::Vector3d p(xm, o.y0 + fy * (o.y1 - o.y0), std::max(o.z0, 0.001) + fz * (o.z1 - o.z0 - 0.002));
        EXPECT_FALSE(InsideAnySolid(a, p)) << lm->id << " " << p.transpose();
      }
    }
    EXPECT_TRUE(InsideAnySolid(a, {xm, o.y0 - 0.05, (o.z0 + o.z1) / 2})) << lm->id;
    EXPECT_TRUE(InsideAnySolid(a, {xm, (o.y0 + o.y1) / 2, o.z1 + 0.05})) << lm->id;
  }
  EXPECT_TRUE(InsideAnySolid(a, {xm, 0.0, 0.5}));   // between the openings
  EXPECT_TRUE(InsideAnySolid(a, {15.95, 0.0, 1.0}));  // back wall
  EXPECT_FALSE(InsideAnySolid(a, {12.5, -1.5, 1.0}));  // inside the house
}

TEST(Arena, RefusesBadFiles) {
  ExpectRefused("[1, 2]", "must be a YAML mapping");
  ExpectRefused("house: {", "not valid YAML");
  ExpectRefused(Edited("world_frame: world", "frame: world"), "'world_frame': missing key");
  ExpectRefused(Edited("  min: [10.0, -4.0, 0.0]\n", ""), "'house.min': missing key");
  ExpectRefused(Edited("wall_thickness: 0.10", "wall_thickness: -0.1"), "'house.wall_thickness': must be positive");
  ExpectRefused(Edited("    width: 0.9", "    width: -0.9"), "'entries.door.width': must be positive");
  ExpectRefused(Edited("    centre_y: -1.5", "    centre_y: -3.8"), "'entries.window': frame does not fit");
  ExpectRefused(Edited("    bottom_z: 0.0", "    bottom_z: 0.3"), "'entries.door.bottom_z'");
  ExpectRefused(Edited("    centre_y: -1.5", "    centre_y: 1.6"), "door and window frames overlap");
  ExpectRefused(Edited("    width: 0.9", "    width: x"), "'entries.door.width': must be a number");
  ExpectRefused(Edited("size: [60.0, 60.0]", "size: [60.0]"), "'ground.size': must be a list of 2");
  ExpectRefused(Edited("[0.80, 0.08, 0.08]", "[1.80, 0.08, 0.08]"), "'entries.door.colour'");
  ExpectRefused(Edited("frame_sides: [left, top, right]", "frame_sides: [left, top, roof]"), "unknown side 'roof'");
  ExpectRefused(Edited("centre: [12.5, -1.5, 0.0]", "centre: [8.0, -1.5, 0.0]"), "'landing_zone': must lie inside");
  EXPECT_THROW(LoadArena("/nonexistent/arena.yaml"), ArenaError);
}

}  // namespace
}  // namespace imav
