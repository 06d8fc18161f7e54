// Ground-truth corner pixels: visibility rules and agreement with the shared camera model.
#include <gtest/gtest.h>

#include "imav_sim/corner_truth.h"
#include "sim_fixture.h"

namespace imav::sim {
namespace {

using test::SharedWorld;
using test::World;

// The optical pose of a drone at `p` with yaw `yaw` and level attitude.
Eigen::Isometry3d OpticalAt(const Eigen::Vector3d& p, double yaw) {
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  base.translation() = p;
  return base * SharedWorld().mount.BaseToOptical();
}

TEST(CornerTruth, BothFramesSeenFromTheTakeoffPoint) {
  const World& w = SharedWorld();
  const auto truth = ProjectCorners(w.arena, w.camera, OpticalAt({0, 0, 1.0}, 0.0));
  ASSERT_EQ(truth.size(), 2u);
  for (const LandmarkTruth& t : truth) {
    const Landmark& lm = w.arena.LandmarkById(t.id);
    for (int i = 0; i < 4; ++i) {
      ASSERT_TRUE(t.valid[i]) << t.id << " corner " << i;
      Eigen::Vector2d px;
      const Eigen::Vector3d p = OpticalAt({0, 0, 1.0}, 0.0).inverse() * lm.outer_corners[i];
      ASSERT_TRUE(w.camera.Project(p, &px));
      EXPECT_LT((px - t.raw[i]).norm(), 1e-9);
      EXPECT_LT((w.camera.DistortPixel(t.undistorted[i]) - t.raw[i]).norm(), 1e-6);
    }
  }
  // Door left of the window (it has larger y, so smaller u), top corners above bottom ones.
  const LandmarkTruth& door = truth[0].id == "door" ? truth[0] : truth[1];
  const LandmarkTruth& window = truth[0].id == "door" ? truth[1] : truth[0];
  EXPECT_LT(door.raw[kTopLeft].x(), window.raw[kTopLeft].x());
  EXPECT_LT(door.raw[kTopLeft].y(), door.raw[kBottomLeft].y());
  EXPECT_LT(door.raw[kTopLeft].x(), door.raw[kTopRight].x());
}

TEST(CornerTruth, NothingWhenLookingAway) {
  const World& w = SharedWorld();
  EXPECT_TRUE(ProjectCorners(w.arena, w.camera, OpticalAt({0, 0, 1.0}, M_PI)).empty());
}

TEST(CornerTruth, CloseUpMarksCornersOutsideTheImageInvalid) {
  const World& w = SharedWorld();
  const Eigen::Vector3d c = w.arena.door.OpeningCentre(w.arena.FacadeX());
  // Level at the door's top, 1.5 m away: the top corners are in view, the bottom ones 2 m below
  // are far outside the vertical field of view.
  const auto truth = ProjectCorners(w.arena, w.camera, OpticalAt({c.x() - 1.5, c.y(), 2.0}, 0.0));
  ASSERT_FALSE(truth.empty());
  const LandmarkTruth& door = truth[0];
  EXPECT_EQ(door.id, "door");
  EXPECT_TRUE(door.valid[kTopLeft]);
  EXPECT_TRUE(door.valid[kTopRight]);
  EXPECT_FALSE(door.valid[kBottomLeft]);
  EXPECT_FALSE(door.valid[kBottomRight]);
}

TEST(CornerTruth, HiddenFromInsideTheHouse) {
  const World& w = SharedWorld();
  const double inside = w.arena.FacadeX() + 1.0;
  EXPECT_TRUE(ProjectCorners(w.arena, w.camera, OpticalAt({inside, 0, 1.0}, M_PI)).empty());
}

}  // namespace
}  // namespace imav::sim
