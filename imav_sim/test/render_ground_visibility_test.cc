// GroundCellHidden: the ground cells the painter's order may leave out, checked against sight
// lines to sampled points (the images' equality is PaintersOrderDrawsWhatTheDepthBufferDraws).
#include <gtest/gtest.h>

#include <random>

#include "imav_sim/render/distortion_map.h"
#include "imav_sim/render/ground_visibility.h"
#include "render_test_util.h"

namespace imav::sim {
namespace {

constexpr double kNear = 0.02;

class GroundVisibilityTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string error;
    ASSERT_TRUE(DistortionMap::Build(m_.camera, 1.0, &map_, &error)) << error;
  }
  bool Hidden(const Eigen::Isometry3d& pose, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) const {
    return GroundCellHidden(m_.arena.house, map_.pinhole(), pose, kNear, lo, hi);
  }
  // Whether the view shows the ground point p with nothing of the house in front of it.
  bool Visible(const Eigen::Isometry3d& pose, const Eigen::Vector3d& p) const {
    const PinholeView& v = map_.pinhole();
    const Eigen::Vector3d c = pose.inverse(Eigen::Isometry) * p;
    if (c.z() < kNear) return false;
    const double u = v.fx * c.x() / c.z() + v.cx, w = v.fy * c.y() / c.z() + v.cy;
    if (u < -0.5 || u > v.width - 0.5 || w < -0.5 || w > v.height - 0.5) return false;
    const Box& h = m_.arena.house;
    const Eigen::Vector3d from = pose.translation();
    for (int k = 1; k < 2000; ++k) {  // steps of at most 3 cm along a sight line of at most 60 m
      const Eigen::Vector3d q = from + (p - from) * (k / 2000.0);
      if ((q.array() > h.min.array()).all() && (q.array() < h.max.array()).all()) return false;
    }
    return true;
  }
  test::Models m_;
  DistortionMap map_;
};

TEST_F(GroundVisibilityTest, TheGroundBehindTheHouseIsHiddenFromInFront) {
  const Box& h = m_.arena.house;
  const Eigen::Vector2d behind_lo(h.max.x(), h.min.y()), behind_hi(h.max.x() + 20.0, h.max.y());
  // From the take-off point and from 2 m in front of the window, below the roof.
  EXPECT_TRUE(Hidden(test::OpticalInWorld(m_, 0.0, 0.0, 1.0, 0.0), behind_lo, behind_hi));
  EXPECT_TRUE(Hidden(test::OpticalInWorld(m_, 8.0, -1.5, 1.5, 0.0), behind_lo, behind_hi));
  // From above the roof the ground beyond it shows.
  EXPECT_FALSE(Hidden(test::OpticalInWorld(m_, 2.0, 0.0, 6.0, 0.0, 20.0), behind_lo, behind_hi));
  // Right behind the house, from its side: hidden as well.
  const Eigen::Vector2d side_lo(h.min.x(), h.min.y() - 20.0), side_hi(h.max.x(), h.min.y());
  EXPECT_TRUE(Hidden(test::OpticalInWorld(m_, 13.0, 10.0, 1.0, -90.0), side_lo, side_hi));
}

TEST_F(GroundVisibilityTest, TheGroundInFrontAndBesideIsDrawn) {
  const Box& h = m_.arena.house;
  const Eigen::Isometry3d takeoff = test::OpticalInWorld(m_, 0.0, 0.0, 1.0, 0.0);
  EXPECT_FALSE(Hidden(takeoff, {-20.0, h.min.y()}, {h.min.x(), h.max.y()}));
  EXPECT_FALSE(Hidden(takeoff, {h.max.x(), h.max.y()}, {h.max.x() + 20.0, h.max.y() + 20.0}));
  // Behind the camera there is nothing to draw.
  EXPECT_TRUE(Hidden(test::OpticalInWorld(m_, 0.0, 0.0, 1.0, 180.0), {2.0, -5.0}, {8.0, 5.0}));
}

TEST_F(GroundVisibilityTest, NoPointOfAHiddenCellIsInSight) {
  // Random poses around the house and random cells; every cell called hidden is checked at
  // sampled points, each of which must be out of view or behind the house.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Box& h = m_.arena.house;
  int hidden = 0, checked = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const double angle = 2 * M_PI * unit(rng), radius = 4.5 + 20.0 * unit(rng);
    const Eigen::Vector3d centre = (h.min + h.max) / 2;
    const Eigen::Isometry3d pose =
        test::OpticalInWorld(m_, centre.x() + radius * std::cos(angle), centre.y() + radius * std::sin(angle),
                             0.2 + 3.5 * unit(rng), 360.0 * unit(rng), 50.0 * (unit(rng) - 0.5), 30.0 * (unit(rng) - 0.5));
    const Eigen::Vector2d a(centre.x() - 25 + 50 * unit(rng), centre.y() - 25 + 50 * unit(rng));
    const Eigen::Vector2d b = a + Eigen::Vector2d(1.0 + 15 * unit(rng), 1.0 + 15 * unit(rng));
    if (!Hidden(pose, a, b)) continue;
    ++hidden;
    for (int i = 0; i < 200; ++i) {
      const Eigen::Vector3d p(a.x() + (b.x() - a.x()) * unit(rng), a.y() + (b.y() - a.y()) * unit(rng), 0.0);
      ++checked;
      ASSERT_FALSE(Visible(pose, p)) << "trial " << trial << " point " << p.transpose();
    }
  }
  EXPECT_GT(hidden, 40) << "too few hidden cells to test";
}

}  // namespace
}  // namespace imav::sim
