#include "imav_common/ros/landmark_conversion.h"

#include <gtest/gtest.h>

namespace imav {
namespace {

TEST(LandmarkConversion, CornerKGoesToSlots2kAnd2kPlus1) {
  const std::array<Eigen::Vector2d, 4> raw = {Eigen::Vector2d(1.0, 2.0), Eigen::Vector2d(3.0, 4.0),
                                              Eigen::Vector2d(5.0, 6.0), Eigen::Vector2d(7.0, 8.0)};
  std::array<Eigen::Vector2d, 4> undistorted;
  for (int k = 0; k < 4; ++k) undistorted[k] = raw[k] + Eigen::Vector2d(0.25, -0.5);
  const imav_msgs::Landmark m =
      ToLandmarkMsg("window", 0.75, raw, undistorted, {0.1, 0.2, 0.3, 0.4}, {true, false, true, true});
  EXPECT_EQ(m.id, "window");
  EXPECT_EQ(m.score, 0.75);
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(m.corners_raw[2 * k], raw[k].x());
    EXPECT_EQ(m.corners_raw[2 * k + 1], raw[k].y());
    EXPECT_EQ(m.corners_undistorted[2 * k], undistorted[k].x());
    EXPECT_EQ(m.corners_undistorted[2 * k + 1], undistorted[k].y());
  }
  EXPECT_EQ(m.sigma_px[2], 0.3);
  EXPECT_FALSE(m.corner_valid[1]);
  EXPECT_TRUE(m.corner_valid[3]);
}

}  // namespace
}  // namespace imav
