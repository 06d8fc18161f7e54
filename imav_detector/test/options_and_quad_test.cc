// The options (validation, the config file) and the quadrilateral geometry.
#include <gtest/gtest.h>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <type_traits>

#include "imav_detector/detector_options.h"
#include "imav_detector/quad.h"

namespace imav::detector {
namespace {

TEST(DetectorOptions, DefaultsAreValid) { EXPECT_EQ(DetectorOptions().Validate(), ""); }

// config/detector.yaml (flat "key: value  # comment" lines) names every option once, with its default.
TEST(DetectorOptions, TheConfigFileListsEveryOptionWithItsDefault) {
  std::ifstream in(std::string(IMAV_DETECTOR_CONFIG_DIR) + "/detector.yaml");
  ASSERT_TRUE(in.good());
  std::map<std::string, std::string> file;
  for (std::string line; std::getline(in, line);) {
    line = line.substr(0, line.find('#'));
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    std::istringstream value(line.substr(colon + 1));
    std::string v;
    value >> v;
    EXPECT_TRUE(file.emplace(line.substr(0, colon), v).second) << "twice: " << line;
  }
  DetectorOptions defaults;
  size_t count = 0;
  VisitOptions(&defaults, [&](const char* name, auto* field) {
    ++count;
    const auto it = file.find(name);
    ASSERT_NE(it, file.end()) << name << " is missing from detector.yaml";
    using T = std::remove_pointer_t<decltype(field)>;
    if constexpr (std::is_same_v<T, bool>) {
      EXPECT_EQ(it->second, *field ? "true" : "false") << name;
    } else {
      EXPECT_DOUBLE_EQ(std::stod(it->second), static_cast<double>(*field)) << name;
    }
  });
  EXPECT_EQ(file.size(), count) << "detector.yaml has keys no option reads";
}

TEST(DetectorOptions, TheCoarseScaleFollowsTheImageWidth) {
  const DetectorOptions automatic;
  EXPECT_EQ(automatic.CoarseScaleFor(640), 2);
  EXPECT_EQ(automatic.CoarseScaleFor(1280), 4);
  DetectorOptions fixed;
  fixed.coarse_scale = 3;
  EXPECT_EQ(fixed.CoarseScaleFor(1280), 3);
}

TEST(DetectorOptions, BadValuesAreNamed) {
  DetectorOptions o;
  o.coarse_scale = -1;
  o.min_chroma_seed = 1.5;
  o.blue_max_hue_deg = 200.0;
  const std::string bad = o.Validate();
  EXPECT_NE(bad.find("coarse_scale"), std::string::npos) << bad;
  EXPECT_NE(bad.find("min_chroma_seed"), std::string::npos) << bad;
  EXPECT_NE(bad.find("blue_max_hue_deg"), std::string::npos) << bad;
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
