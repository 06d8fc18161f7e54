// GroundCellHidden, GroundRows, FacadeRows and FrameBoxes: the ground cells the painter's order
// may leave out and the rows it may fill as blocks, checked against sight lines. The rendered
// images are compared with the depth-buffered path's in PaintersOrderDrawsWhatTheDepthBufferDraws
// and across lightings in LightingChangesRefillWithTheRightColours (render_scene_test.cc).
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "imav_sim/render/distortion_map.h"
#include "imav_sim/render/view_regions.h"
#include "render_test_util.h"

namespace imav::sim {
namespace {

constexpr double kNear = 0.02;

class ViewRegionsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string error;
    ASSERT_TRUE(DistortionMap::Build(m_.camera, 1.0, &map_, &error)) << error;
  }
  bool Hidden(const Eigen::Isometry3d& pose, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) const {
    return GroundCellHidden(m_.arena.house, map_.pinhole(), pose, kNear, lo, hi);
  }
  // Whether the point p is within the view's pixels and beyond the near plane.
  bool InView(const Eigen::Isometry3d& pose, const Eigen::Vector3d& p) const {
    const PinholeView& v = map_.pinhole();
    const Eigen::Vector3d c = pose.inverse(Eigen::Isometry) * p;
    if (c.z() < kNear) return false;
    const double u = v.fx * c.x() / c.z() + v.cx, w = v.fy * c.y() / c.z() + v.cy;
    return u >= -0.5 && u <= v.width - 0.5 && w >= -0.5 && w <= v.height - 0.5;
  }
  // Whether the view shows the ground point p with nothing of the house in front of it.
  bool Visible(const Eigen::Isometry3d& pose, const Eigen::Vector3d& p) const {
    if (!InView(pose, p)) return false;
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

TEST_F(ViewRegionsTest, TheGroundBehindTheHouseIsHiddenFromInFront) {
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

TEST_F(ViewRegionsTest, TheGroundInFrontAndBesideIsDrawn) {
  const Box& h = m_.arena.house;
  const Eigen::Isometry3d takeoff = test::OpticalInWorld(m_, 0.0, 0.0, 1.0, 0.0);
  EXPECT_FALSE(Hidden(takeoff, {-20.0, h.min.y()}, {h.min.x(), h.max.y()}));
  EXPECT_FALSE(Hidden(takeoff, {h.max.x(), h.max.y()}, {h.max.x() + 20.0, h.max.y() + 20.0}));
  // Behind the camera there is nothing to draw.
  EXPECT_TRUE(Hidden(test::OpticalInWorld(m_, 0.0, 0.0, 1.0, 180.0), {2.0, -5.0}, {8.0, 5.0}));
}

TEST_F(ViewRegionsTest, NoPointOfAHiddenCellIsInSight) {
  // Random poses around the house (outside it, as the renderer asks) and random cells; every cell
  // called hidden is checked at sampled points, each of which must be out of view or behind the
  // house. Enough of them must be in view, so that the house's hiding is what is tested.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Box& h = m_.arena.house;
  int behind_house = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const double angle = 2 * M_PI * unit(rng), radius = 4.5 + 20.0 * unit(rng);
    const Eigen::Vector3d centre = (h.min + h.max) / 2;
    const Eigen::Isometry3d pose =
        test::OpticalInWorld(m_, centre.x() + radius * std::cos(angle), centre.y() + radius * std::sin(angle),
                             0.2 + 3.5 * unit(rng), 360.0 * unit(rng), 50.0 * (unit(rng) - 0.5), 30.0 * (unit(rng) - 0.5));
    const Eigen::Vector3d camera = pose.translation();
    if ((camera.array() > h.min.array() - 0.1).all() && (camera.array() < h.max.array() + 0.1).all()) continue;
    // Cells near the house, where it hides some.
    const Eigen::Vector2d a(centre.x() - 15 + 30 * unit(rng), centre.y() - 15 + 30 * unit(rng));
    const Eigen::Vector2d b = a + Eigen::Vector2d(1.0 + 6 * unit(rng), 1.0 + 6 * unit(rng));
    if (!Hidden(pose, a, b)) continue;
    for (int i = 0; i < 100; ++i) {
      const Eigen::Vector3d p(a.x() + (b.x() - a.x()) * unit(rng), a.y() + (b.y() - a.y()) * unit(rng), 0.0);
      ASSERT_FALSE(Visible(pose, p)) << "trial " << trial << " point " << p.transpose();
      behind_house += InView(pose, p);
    }
  }
  EXPECT_GT(behind_house, 5000) << "too few points in view behind the house to test";
}

TEST_F(ViewRegionsTest, GroundRowsAreTheRowsBelowTheHorizon) {
  const Eigen::Vector2d half = m_.arena.ground_size / 2;
  const Eigen::Vector2d lo = m_.arena.ground_centre - half, hi = m_.arena.ground_centre + half;
  const PinholeView& v = map_.pinhole();
  // Level at 1 m over the take-off point: the ground's far edge, a line square to the view d metres
  // ahead, is the image row v = cy + fy / d, the last of the ground rows.
  const Eigen::Isometry3d takeoff = test::OpticalInWorld(m_, 0.0, 0.0, 1.0, 0.0);
  const RowSpan level = GroundRows(v, takeoff, kNear, lo, hi);
  const double d = hi.x() - takeoff.translation().x();
  const double horizon_row = v.height - 1 - (v.cy + v.fy / d);
  EXPECT_EQ(level.first, 0);
  EXPECT_NEAR(level.last, horizon_row, 2.0);
  // Looking up at the sky: none; looking down from 2 m: all.
  const RowSpan up = GroundRows(v, test::OpticalInWorld(m_, 0.0, 0.0, 1.0, 0.0, -60.0), kNear, lo, hi);
  EXPECT_EQ(up.last - up.first, 0);
  const RowSpan down = GroundRows(v, test::OpticalInWorld(m_, 0.0, 0.0, 2.0, 0.0, 80.0), kNear, lo, hi);
  EXPECT_EQ(down.first, 0);
  EXPECT_EQ(down.last, v.height);
}

TEST_F(ViewRegionsTest, EveryPixelOfTheGroundRowsSeesTheGround) {
  // Random poses, rolled and pitched; every pixel of the rows returned must look at the ground
  // rectangle beyond the near plane.
  const Eigen::Vector2d half = m_.arena.ground_size / 2;
  const Eigen::Vector2d lo = m_.arena.ground_centre - half, hi = m_.arena.ground_centre + half;
  const PinholeView& v = map_.pinhole();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int rows = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Isometry3d pose =
        test::OpticalInWorld(m_, -20 + 50 * unit(rng), -25 + 50 * unit(rng), 0.05 + 4 * unit(rng), 360 * unit(rng),
                             60 * (unit(rng) - 0.5), 60 * (unit(rng) - 0.5));
    const RowSpan span = GroundRows(v, pose, kNear, lo, hi);
    ASSERT_LE(span.first, span.last);
    for (int row = span.first; row < span.last; ++row, ++rows) {
      for (int u = 0; u < v.width; u += 7) {
        const Eigen::Vector3d ray = pose.linear() * Eigen::Vector3d((u - v.cx) / v.fx, (v.height - 1 - row - v.cy) / v.fy, 1);
        ASSERT_LT(ray.z(), 0) << "trial " << trial << " row " << row;
        const double t = -pose.translation().z() / ray.z();
        const Eigen::Vector3d hit = pose.translation() + t * ray;
        ASSERT_GE(t, kNear) << "trial " << trial;
        ASSERT_TRUE((hit.head<2>().array() >= lo.array()).all() && (hit.head<2>().array() <= hi.array()).all())
            << "trial " << trial << " row " << row << " hits " << hit.transpose();
      }
    }
  }
  EXPECT_GT(rows, 10000) << "too few ground rows to test";
}

TEST_F(ViewRegionsTest, NearTheFacadeOnlyTheFramesNeedDrawing) {
  const PinholeView& v = map_.pinhole();
  const std::array<double, 2> margins = {0.02, 0.02};
  // 2 m before the window, squarely: every row sees the wall, and the window's frame is the one box.
  const Eigen::Isometry3d near = test::OpticalInWorld(m_, 8.0, -1.5, 1.5, 0.0);
  const RowSpan rows = FacadeRows(m_.arena, v, near, kNear);
  EXPECT_EQ(rows.first, 0);
  EXPECT_EQ(rows.last, v.height);
  const std::optional<std::vector<PixelRect>> boxes = FrameBoxes(m_.arena, v, near, kNear, margins);
  ASSERT_TRUE(boxes.has_value());
  ASSERT_EQ(boxes->size(), 1u);
  // The frame's outer width plus both margins, seen from the camera 0.21 m ahead of the body.
  const auto& corners = m_.arena.window.outer_corners;
  const double frame_px = v.fx * (corners[kTopLeft].y() - corners[kTopRight].y() + 2 * 0.02) / (2.0 - 0.21);
  EXPECT_NEAR((*boxes)[0].x1 - (*boxes)[0].x0, frame_px, 0.05 * frame_px);
  EXPECT_NEAR((*boxes)[0].y1 - (*boxes)[0].y0, frame_px, 0.05 * frame_px);
  // From the take-off point the façade is narrower than the view, and both frames are in it.
  const Eigen::Isometry3d takeoff = test::OpticalInWorld(m_, 0.0, 0.0, 1.0, 0.0);
  EXPECT_EQ(FacadeRows(m_.arena, v, takeoff, kNear).last, FacadeRows(m_.arena, v, takeoff, kNear).first);
  EXPECT_EQ(FrameBoxes(m_.arena, v, takeoff, kNear, margins)->size(), 2u);
  // 5 m off the façade's middle, where it spans the view's width: a band of rows.
  const RowSpan band = FacadeRows(m_.arena, v, test::OpticalInWorld(m_, 5.0, 0.25, 1.5, 0.0), kNear);
  EXPECT_GT(band.last - band.first, v.height / 2);
  EXPECT_LT(band.last - band.first, v.height);
  // From behind the façade none.
  const RowSpan behind = FacadeRows(m_.arena, v, test::OpticalInWorld(m_, 12.0, -1.5, 1.5, 180.0), kNear);
  EXPECT_EQ(behind.last, behind.first);
}

TEST_F(ViewRegionsTest, TheFacadeRowsOutsideTheFrameBoxesSeeOnlyTheWall) {
  // Random poses 0.3-8 m before the façade, turned, pitched and rolled; every pixel of the façade's
  // rows outside the boxes must look at the wall, off every frame grown by its margin.
  const PinholeView& v = map_.pinhole();
  const Box& h = m_.arena.house;
  const double x = m_.arena.FacadeX();
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int views = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const Eigen::Isometry3d pose = test::OpticalInWorld(m_, x - 0.5 - 7.7 * unit(rng), h.min.y() + 8 * unit(rng),
                                                        0.3 + 2.4 * unit(rng), 50 * (unit(rng) - 0.5),
                                                        40 * (unit(rng) - 0.5), 40 * (unit(rng) - 0.5));
    const std::array<double, 2> margins = {0.05 * unit(rng), 0.05 * unit(rng)};
    const std::optional<std::vector<PixelRect>> boxes = FrameBoxes(m_.arena, v, pose, kNear, margins);
    const RowSpan rows = FacadeRows(m_.arena, v, pose, kNear);
    if (!boxes || rows.last <= rows.first) continue;
    ++views;
    for (int row = rows.first; row < rows.last; row += 2) {
      for (int col = 0; col < v.width; col += 3) {
        if (std::any_of(boxes->begin(), boxes->end(), [&](const PixelRect& b) {
              return col >= b.x0 && col < b.x1 && row >= b.y0 && row < b.y1;
            })) {
          continue;
        }
        const Eigen::Vector3d ray =
            pose.linear() * Eigen::Vector3d((col - v.cx) / v.fx, (v.height - 1 - row - v.cy) / v.fy, 1);
        ASSERT_GT(ray.x(), 0) << "trial " << trial;
        const Eigen::Vector3d hit = pose.translation() + ray * ((x - pose.translation().x()) / ray.x());
        ASSERT_TRUE(hit.y() > h.min.y() && hit.y() < h.max.y() && hit.z() > h.min.z() && hit.z() < h.max.z())
            << "trial " << trial << " pixel " << col << "," << row << " sees " << hit.transpose();
        const auto landmarks = m_.arena.Landmarks();
        for (size_t k = 0; k < landmarks.size(); ++k) {
          const Landmark& lm = *landmarks[k];
          const bool on_frame = hit.y() > lm.outer_corners[kTopRight].y() - margins[k] &&
                                hit.y() < lm.outer_corners[kTopLeft].y() + margins[k] &&
                                hit.z() > lm.outer_corners[kBottomLeft].z() - margins[k] &&
                                hit.z() < lm.outer_corners[kTopLeft].z() + margins[k];
          ASSERT_FALSE(on_frame) << "trial " << trial << " pixel " << col << "," << row << " sees frame " << k;
        }
      }
    }
  }
  EXPECT_GT(views, 60) << "too few views of the wall to test";
}

}  // namespace
}  // namespace imav::sim
