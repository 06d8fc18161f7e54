// The options' validation and the quadrilateral geometry of the shape filter.
#include <gtest/gtest.h>

#include "imav_detector/detector_options.h"
#include "imav_detector/quad.h"

namespace imav::detector {
namespace {

TEST(DetectorOptions, DefaultsAreValid) { EXPECT_EQ(DetectorOptions().Validate(), ""); }

TEST(DetectorOptions, BadValuesAreNamed) {
  DetectorOptions o;
  o.coarse_scale = 0;
  o.min_opponent_ratio = 1.5;
  o.canny_high = 1.0;
  const std::string bad = o.Validate();
  EXPECT_NE(bad.find("coarse_scale"), std::string::npos) << bad;
  EXPECT_NE(bad.find("min_opponent_ratio"), std::string::npos) << bad;
  EXPECT_NE(bad.find("canny_high"), std::string::npos) << bad;
  DetectorOptions n;
  n.max_line_residual_px = std::nan("");
  EXPECT_NE(n.Validate().find("max_line_residual_px"), std::string::npos);
}

TEST(Quad, OrdersAnyStartAndDirectionAsTlTrBrBl) {
  const Quad want{cv::Point2d(10, 20), cv::Point2d(50, 22), cv::Point2d(48, 80), cv::Point2d(12, 78)};
  for (int start = 0; start < 4; ++start) {
    for (const bool reverse : {false, true}) {
      Quad q;
      for (int i = 0; i < 4; ++i) q[i] = want[(start + (reverse ? 4 - i : i)) % 4];
      const Quad got = OrderQuad(q);
      for (int i = 0; i < 4; ++i) EXPECT_EQ(got[i], want[i]) << "start " << start << " reverse " << reverse;
    }
  }
  EXPECT_GT(QuadArea(want), 0.0);  // clockwise on the screen
}

TEST(Quad, RectangleTestRejectsConcaveSkewedAndThin) {
  const DetectorOptions o;
  EXPECT_TRUE(IsPlausibleRectangle({cv::Point2d(0, 0), cv::Point2d(40, 0), cv::Point2d(40, 80), cv::Point2d(0, 80)}, o));
  // Concave (an arrow head).
  EXPECT_FALSE(IsPlausibleRectangle({cv::Point2d(0, 0), cv::Point2d(40, 0), cv::Point2d(10, 10), cv::Point2d(0, 40)}, o));
  // A parallelogram sheared to 30 degree corners.
  EXPECT_FALSE(IsPlausibleRectangle({cv::Point2d(0, 0), cv::Point2d(40, 0), cv::Point2d(109, 40), cv::Point2d(69, 40)}, o));
  // A sliver: sides 1:10.
  EXPECT_FALSE(IsPlausibleRectangle({cv::Point2d(0, 0), cv::Point2d(100, 0), cv::Point2d(100, 8), cv::Point2d(0, 8)}, o));
}

TEST(Quad, IouAndInside) {
  const Quad a{cv::Point2d(0, 0), cv::Point2d(10, 0), cv::Point2d(10, 10), cv::Point2d(0, 10)};
  const Quad b{cv::Point2d(5, 0), cv::Point2d(15, 0), cv::Point2d(15, 10), cv::Point2d(5, 10)};
  EXPECT_NEAR(QuadIou(a, a), 1.0, 1e-6);
  EXPECT_NEAR(QuadIou(a, b), 50.0 / 150.0, 1e-6);
  EXPECT_TRUE(InsideQuad(a, cv::Point2d(5, 5)));
  EXPECT_FALSE(InsideQuad(a, cv::Point2d(11, 5)));
  const Quad half = ScaleQuad(a, 0.5);
  EXPECT_NEAR(half[0].x, 2.5, 1e-12);
  EXPECT_NEAR(half[2].y, 7.5, 1e-12);
}

}  // namespace
}  // namespace imav::detector
