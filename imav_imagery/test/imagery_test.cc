// The generator's own checks: its readers, its lens against OpenCV's projection, the rasteriser's
// edges against cv::projectPoints, the camera effects, determinism and the truth's bookkeeping.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "imav_imagery/generator.h"
#include "imav_imagery/textures.h"

namespace imav::imagery {
namespace {

const std::string kConfig = IMAV_IMAGERY_CONFIG_DIR;

CameraSpec Camera() { return ReadCameraYaml(kConfig + "/ardrone_front.yaml"); }
ArenaSpec Arena() { return ReadArenaYaml(kConfig + "/arena.yaml"); }

TEST(ImageryConfig, ReadsTheCalibrationAndScalesIt) {
  const CameraSpec c = Camera();
  EXPECT_EQ(c.width, 640);
  EXPECT_EQ(c.height, 360);
  EXPECT_DOUBLE_EQ(c.fx, 564.45);
  EXPECT_DOUBLE_EQ(c.cy, 194.37);
  EXPECT_DOUBLE_EQ(c.dist[0], -0.5144);
  const CameraSpec big = ScaleCamera(c, 1280, 720);
  EXPECT_DOUBLE_EQ(big.fx, 2 * 564.45);
  EXPECT_DOUBLE_EQ(big.cx, (324.24 + 0.5) * 2 - 0.5);
  EXPECT_THROW(ScaleCamera(c, 1280, 800), ConfigError);
  EXPECT_THROW(ParseCameraYaml("image_width: 640\n"), ConfigError);
}

TEST(ImageryConfig, ReadsTheFramesOuterCornersFromTheArena) {
  const ArenaSpec a = Arena();
  ASSERT_EQ(a.frames.size(), 2u);
  const FrameSpec& door = a.Frame("door");
  // Opening 0.9 x 2.0 m centred at y = 2.0 from the floor, 0.1 m bars left, top, right (arena.yaml).
  EXPECT_TRUE(door.outer[0].isApprox(Eigen::Vector3d(10.0, 2.55, 2.1)));
  EXPECT_TRUE(door.outer[2].isApprox(Eigen::Vector3d(10.0, 1.45, 0.0)));
  const FrameSpec& window = a.Frame("window");
  EXPECT_TRUE(window.outer[0].isApprox(Eigen::Vector3d(10.0, -0.9, 2.1)));
  EXPECT_TRUE(window.outer[2].isApprox(Eigen::Vector3d(10.0, -2.1, 0.9)));
  EXPECT_TRUE(window.inner[0].isApprox(Eigen::Vector3d(10.0, -1.0, 2.0)));
  EXPECT_THROW(a.Frame("roof"), ConfigError);
}

TEST(ImageryLens, AgreesWithOpenCvsProjectionAndInvertsIt) {
  const CameraSpec c = Camera();
  const Lens lens(c);
  const CameraPose pose;  // optical frame = world
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.75, 0.75), v(-0.4, 0.4);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 200; ++i) pts.emplace_back(u(rng), v(rng), 1.0);
  const auto px = lens.ProjectWithOpenCv(pose, pts);
  for (size_t i = 0; i < pts.size(); ++i) {
    const Eigen::Vector2d mine = lens.Distort(pts[i].head<2>());
    EXPECT_LT((mine - px[i]).norm(), 1e-9) << i;
    Eigen::Vector2d back;
    ASSERT_TRUE(lens.Undistort(px[i], &back));
    EXPECT_LT((lens.Distort(back) - px[i]).norm(), 1e-9);
    EXPECT_LT((back - pts[i].head<2>()).norm(), 1e-9);
  }
}

// The rasteriser's rays come from a bilinear grid of the exact inverse: a micro-pixel budget
// would be hidden by the 1/68 px of the supersampling, 1e-3 px is what the grid must hold.
TEST(ImageryLens, RasteriserRaysLandOnTheirPixels) {
  for (const CameraSpec& c : {Camera(), ScaleCamera(Camera(), 1280, 720)}) {
    const Rasteriser r(c);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-0.5, c.width - 0.5), v(-0.5, c.height - 0.5);
    double worst = 0;
    for (int i = 0; i < 2000; ++i) {
      const Eigen::Vector2d px(u(rng), v(rng));
      worst = std::max(worst, (r.lens().Distort(r.RayAt(px.x(), px.y())) - px).norm());
    }
    EXPECT_LT(worst, 1e-3) << c.width;
  }
}

// The largest difference, over straight edges through a pixel, between the fraction of the
// supersampling rays on one side and the area on that side: the coverage error of one pixel.
double LatticeDiscrepancy() {
  const auto rays = Rasteriser::SubpixelOffsets();
  double worst = 0;
  for (int a = 0; a < 360; ++a) {
    const double th = a * M_PI / 360.0;
    const Eigen::Vector2d n(std::cos(th), std::sin(th));
    for (int c = -200; c <= 200; ++c) {
      const double offset = c / 200.0 * 0.75;
      int below = 0;
      for (const auto& r : rays) below += n.dot(r) < offset;
      // The area of the pixel's square on that side: the square clipped by the half-plane.
      const Eigen::Vector2d sq[4] = {{-0.5, -0.5}, {0.5, -0.5}, {0.5, 0.5}, {-0.5, 0.5}};
      std::vector<Eigen::Vector2d> poly;
      for (int i = 0; i < 4; ++i) {
        const Eigen::Vector2d& p = sq[i];
        const Eigen::Vector2d& q = sq[(i + 1) % 4];
        const double dp = n.dot(p) - offset, dq = n.dot(q) - offset;
        if (dp < 0) poly.push_back(p);
        if ((dp < 0) != (dq < 0)) poly.push_back(p + dp / (dp - dq) * (q - p));
      }
      double area = 0;
      for (size_t i = 0; i < poly.size(); ++i) {
        const auto& p = poly[i];
        const auto& q = poly[(i + 1) % poly.size()];
        area += 0.5 * (p.x() * q.y() - q.x() * p.y());
      }
      worst = std::max(worst, std::abs(static_cast<double>(below) / rays.size() - std::abs(area)));
    }
  }
  return worst;
}

// A flat wall with one dark painted rectangle, seen obliquely and rolled. Each pixel is the
// fraction of its square the paint covers, so down a pixel column the sum of the coverage is the
// edge's depth into the column: it must be where cv::projectPoints puts the rectangle's top edge,
// within the error of the pixels the edge crosses (at most two in a column: its slope is below 1),
// each off by at most the lattice's discrepancy, plus the ray grid's 1e-3 px.
TEST(ImageryRaster, EdgesLieWhereOpenCvProjectsThem) {
  const Rasteriser r(Camera());
  Scene scene;
  Surface wall;
  wall.origin = {10, 4, 0}, wall.a = {0, -1, 0}, wall.b = {0, 0, 1}, wall.length_a = 8, wall.length_b = 3;
  wall.albedo = Rgb(0.8f, 0.8f, 0.8f);
  wall.paints.push_back({{3.0, 5.0, 0.8, 2.2}, Rgb(0.1f, 0.1f, 0.1f), 0.0f});  // y from -1 to 1, z 0.8-2.2
  scene.surfaces.push_back(wall);
  scene.lighting.ambient = Rgb(1, 1, 1);
  const CameraPose pose = LookAt({4.0, 1.5, 1.2}, {10, 0, 1.5}, 3.0, -2.0, 17.0);
  const cv::Mat img = r.Render(scene, pose);
  const Eigen::Vector3d TL(10, 1, 2.2), TR(10, -1, 2.2);
  std::vector<Eigen::Vector3d> dense;
  for (int k = 0; k <= 2000; ++k) dense.push_back(TL + (TR - TL) * (k / 2000.0));
  const auto dp = r.lens().ProjectWithOpenCv(pose, dense);
  int checked = 0;
  double worst = 0;
  for (size_t k = 100; k + 100 < dp.size(); k += 100) {
    const int u = static_cast<int>(std::lround(dp[k].x()));
    // The truth at this column's centre, between the dense projections that straddle it.
    double vt = NAN;
    for (size_t j = 0; j + 1 < dp.size(); ++j) {
      if ((dp[j].x() - u) * (dp[j + 1].x() - u) <= 0 && dp[j].x() != dp[j + 1].x()) {
        vt = dp[j].y() + (u - dp[j].x()) / (dp[j + 1].x() - dp[j].x()) * (dp[j + 1].y() - dp[j].y());
        break;
      }
    }
    ASSERT_TRUE(std::isfinite(vt));
    const int v0 = static_cast<int>(std::floor(vt)) - 5, v1 = static_cast<int>(std::floor(vt)) + 5;
    double covered = 0;
    for (int v = v0; v <= v1; ++v) covered += (0.8 - img.at<cv::Vec3f>(v, u)[0]) / 0.7;
    const double v_edge = v1 + 0.5 - covered;
    worst = std::max(worst, std::abs(v_edge - vt));
    ++checked;
  }
  EXPECT_GE(checked, 15);
  const double discrepancy = LatticeDiscrepancy();
  EXPECT_LT(discrepancy, 0.1);  // a usable lattice: 55 rays, no line leaves more than 5 out of place
  EXPECT_LT(worst, 2.0 * discrepancy + 1e-3) << "discrepancy " << discrepancy;
  RecordProperty("lattice_discrepancy", std::to_string(discrepancy));
  RecordProperty("worst_edge_error_px", std::to_string(worst));
}

TEST(ImageryEffects, KeepEdgesInPlaceAndCompress) {
  const CameraSpec c = Camera();
  cv::Mat radiance(c.height, c.width, CV_32FC3, cv::Scalar(0.1, 0.1, 0.1));
  radiance(cv::Rect(300, 0, 340, c.height)).setTo(cv::Scalar(0.7, 0.7, 0.7));  // a step at u = 299.5
  CameraEffects e;
  e.optical_blur_sigma_px = 1.2, e.motion_blur_px = 4.0, e.motion_blur_angle_deg = 0.0, e.gamma = 1.0;
  const cv::Mat out = ApplyCameraEffects(radiance, e, c, 1);
  ASSERT_EQ(out.type(), CV_8UC3);
  // Symmetric blurs leave the half-way crossing of a step where it was.
  const cv::Vec3b* row = out.ptr<cv::Vec3b>(180);
  const double mid = 0.5 * (row[250][0] + row[350][0]);
  double crossing = -1;
  for (int u = 280; u < 320; ++u) {
    if (row[u][0] < mid && row[u + 1][0] >= mid) crossing = u + (mid - row[u][0]) / (row[u + 1][0] - row[u][0]);
  }
  EXPECT_NEAR(crossing, 299.5, 0.05);  // 8-bit quantisation of a ramp over ~6 px: < 1/20 px
  const cv::Mat jpg = JpegRoundTrip(out, 40);
  EXPECT_EQ(jpg.size(), out.size());
  EXPECT_GT(cv::norm(jpg, out, cv::NORM_L1), 0.0);
}

TEST(ImageryGenerator, IsDeterministicPerSeedAndItsTruthIsConsistent) {
  const Generator gen(Arena(), Camera());
  const GeneratedImage a = gen.Generate(ViewKind::kFull, 7), b = gen.Generate(ViewKind::kFull, 7);
  const GeneratedImage c = gen.Generate(ViewKind::kFull, 8);
  EXPECT_EQ(cv::norm(a.rgb, b.rgb, cv::NORM_L1), 0.0);
  EXPECT_GT(cv::norm(a.rgb, c.rgb, cv::NORM_L1), 0.0);
  int full = 0;
  for (uint64_t seed = 1; seed <= 12; ++seed) {
    const GeneratedImage img = gen.Generate(ViewKind::kFull, seed);
    ASSERT_EQ(img.frames.size(), 2u);
    for (const FrameTruth& t : img.frames) {
      if (!t.fully_visible) continue;
      ++full;
      for (int k = 0; k < 4; ++k) {
        EXPECT_TRUE(t.corner_visible[k]) << seed << " " << t.id << " " << k;
        EXPECT_TRUE(gen.rasteriser().lens().InImage(t.outer[k], 4.0));
      }
      EXPECT_GT(t.bar_px, 0.0);
      EXPECT_GT(t.height_px, 10 * t.bar_px);
    }
  }
  EXPECT_GE(full, 12);  // every full view has at least the frame it was aimed at
  const GeneratedImage n = gen.Generate(ViewKind::kNegative, 3);
  EXPECT_FALSE(n.conditions.distractors.empty());
  const std::string json = TruthJson(n, "x.png");
  EXPECT_NE(json.find("\"kind\":\"negative\""), std::string::npos);
}

}  // namespace
}  // namespace imav::imagery
