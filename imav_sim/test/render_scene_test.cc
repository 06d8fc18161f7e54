// What the camera sees where: sky, ground, dark openings, red and blue bars; determinism and noise;
// bad inputs.
#include <gtest/gtest.h>

#include "imav_sim/renderer.h"
#include "render_test_util.h"

namespace imav::sim {
namespace {

using test::Image;
using test::Models;

class RenderSceneTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string error;
    renderer_ = MakeOsMesaRenderer(m_.arena, m_.camera, &error);
    ASSERT_TRUE(renderer_) << error;
  }
  Image Render(const Eigen::Isometry3d& pose, const RenderSettings& settings, uint64_t seed = 1) {
    Image image{m_.camera.width, m_.camera.height, {}};
    std::string error;
    EXPECT_TRUE(renderer_->Render(pose, pose, settings, seed, &image.rgb, &error)) << error;
    return image;
  }
  // The pixel where a world point appears, rounded to the nearest pixel centre.
  Eigen::Vector2i PixelOf(const Eigen::Isometry3d& optical_in_world, const Eigen::Vector3d& p_world) const {
    Eigen::Vector2d px;
    EXPECT_TRUE(m_.camera.Project(optical_in_world.inverse() * p_world, &px));
    EXPECT_TRUE(m_.camera.InImage(px, 1.0)) << px.transpose();
    return px.array().round().cast<int>();
  }
  Models m_;
  std::unique_ptr<Renderer> renderer_;
};

TEST_F(RenderSceneTest, SeesSkyGroundOpeningsAndColouredBars) {
  const Eigen::Isometry3d pose = test::OpticalInWorld(m_, 0.0, 0.0, 1.0, 0.0);
  const RenderSettings s = test::NoiseFree();
  const Image image = Render(pose, s);
  ASSERT_EQ(image.rgb.size(), size_t(640 * 360 * 3));
  const double x = m_.arena.FacadeX();

  // Sky above the roof, exactly its colour times the exposure.
  const Eigen::Vector2i sky = PixelOf(pose, {x, 0.0, 3.6});
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(image.At(sky.x(), sky.y())[c], 255 * m_.arena.sky_colour[c], 1.0);

  // Ground in front of the house: lit from the sun (it faces up), so ambient plus the sun's cosine.
  const Eigen::Vector3d towards_sun = -s.sun_direction.normalized();
  const double ground_light = s.ambient + s.sun * std::max(0.0, towards_sun.z());
  const Eigen::Vector2i ground = PixelOf(pose, {4.0, 0.0, 0.0});
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(image.At(ground.x(), ground.y())[c], 255 * m_.arena.ground_colour[c] * ground_light, 1.0);
  }

  // Through the window's centre and high in the door: the dark interior, far darker than the wall.
  const double wall = 255 * m_.arena.wall_colour.minCoeff() * s.ambient;
  for (const Eigen::Vector3d& p : {m_.arena.window.OpeningCentre(x), Eigen::Vector3d(x, 2.0, 1.6)}) {
    const Eigen::Vector2i px = PixelOf(pose, p);
    for (int c = 0; c < 3; ++c) {
      EXPECT_LE(image.At(px.x(), px.y())[c], 255 * m_.arena.interior_colour[c] * (s.ambient + s.sun) + 1.0);
      EXPECT_LT(image.At(px.x(), px.y())[c], wall / 3);
    }
  }

  // The middle of every bar has its landmark's colour: red bars O1 high, blue bars O2 high.
  for (const Landmark* lm : m_.arena.Landmarks()) {
    const bool red = lm->id == "door";
    for (const FacadeRect& bar : lm->bars) {
      const Eigen::Vector2i px = PixelOf(pose, {x, (bar.y0 + bar.y1) / 2, (bar.z0 + bar.z1) / 2});
      const double o1 = image.O1(px.x(), px.y()), o2 = image.O2(px.x(), px.y());
      // Shaded colour's contrast: (R - G) or (B - G) of the albedo under ambient light only (the
      // façade faces away from the default sun), at least half of it with anti-aliasing at 10 m.
      const double expected = 255 * s.ambient * (red ? lm->colour.x() - lm->colour.y() : lm->colour.z() - lm->colour.y()) /
                              std::sqrt(2.0);
      EXPECT_GT(red ? o1 : o2, expected / 2) << lm->id;
      EXPECT_LT(red ? o2 : o1, 10.0) << lm->id;
    }
  }
}

TEST_F(RenderSceneTest, SameSeedSameBytesOtherSeedOtherBytes) {
  const Eigen::Isometry3d pose = test::OpticalInWorld(m_, 1.0, -0.5, 1.2, 5.0, 2.0);
  RenderSettings s;
  s.noise_sigma = 2.0;
  const Image a = Render(pose, s, 7), b = Render(pose, s, 7), c = Render(pose, s, 8);
  EXPECT_EQ(a.rgb, b.rgb);
  EXPECT_NE(a.rgb, c.rgb);
  // A second renderer instance draws the same bytes too.
  std::string error;
  auto other = MakeOsMesaRenderer(m_.arena, m_.camera, &error);
  ASSERT_TRUE(other) << error;
  std::vector<uint8_t> d;
  ASSERT_TRUE(other->Render(pose, pose, s, 7, &d, &error)) << error;
  EXPECT_EQ(a.rgb, d);
}

TEST_F(RenderSceneTest, NoiseHasTheRequestedSigma) {
  const Eigen::Isometry3d pose = test::OpticalInWorld(m_, 0.0, 0.0, 1.0, 0.0);
  RenderSettings s = test::NoiseFree();
  const Image clean = Render(pose, s);
  s.noise_sigma = 6.0;
  const Image noisy = Render(pose, s, 12345);
  // Only values the clamp cannot reach (4.5 sigma from 0 and 255).
  double sum = 0, sum2 = 0;
  size_t n = 0;
  for (size_t i = 0; i < clean.rgb.size(); ++i) {
    if (clean.rgb[i] < 30 || clean.rgb[i] > 225) continue;
    const double d = double(noisy.rgb[i]) - double(clean.rgb[i]);
    sum += d, sum2 += d * d, ++n;
  }
  ASSERT_GT(n, 100000u);
  const double mean = sum / n, var = sum2 / n - mean * mean;
  // Rounding the noisy value adds up to 1/12 grey level^2 and the clean value's rounding error is
  // at most 1/2 of a level (mean and variance effects of 1/4 at most); 5 standard errors of sampling.
  const double sigma2 = s.noise_sigma * s.noise_sigma;
  EXPECT_NEAR(mean, 0.0, 5 * s.noise_sigma / std::sqrt(double(n)) + 0.05);
  EXPECT_NEAR(var, sigma2, 5 * sigma2 * std::sqrt(2.0 / n) + 1.0 / 12 + 0.25);
}

TEST_F(RenderSceneTest, MotionBlurAveragesTheExposure) {
  const Eigen::Isometry3d end = test::OpticalInWorld(m_, 0.0, 0.0, 1.0, 0.0);
  const Eigen::Isometry3d start = test::OpticalInWorld(m_, 0.0, 0.4, 1.0, 0.0);
  RenderSettings s = test::NoiseFree();
  const Image sharp = Render(end, s);
  s.motion_blur_samples = 8;
  Image blurred{m_.camera.width, m_.camera.height, {}};
  std::string error;
  ASSERT_TRUE(renderer_->Render(end, end, s, 1, &blurred.rgb, &error)) << error;
  // No motion: the average of identical sub-frames is the sharp frame.
  EXPECT_EQ(blurred.rgb, sharp.rgb);
  ASSERT_TRUE(renderer_->Render(end, start, s, 1, &blurred.rgb, &error)) << error;
  // Moving 0.4 m sideways at 10 m smears a vertical bar edge over about 22 pixels: the door's
  // left bar centre keeps only part of its red.
  const Eigen::Vector2i px = PixelOf(end, {m_.arena.FacadeX(), 2.5, 1.0});
  EXPECT_GT(sharp.O1(px.x(), px.y()), 40.0);
  EXPECT_LT(blurred.O1(px.x(), px.y()), 0.6 * sharp.O1(px.x(), px.y()));
  EXPECT_GT(blurred.O1(px.x(), px.y()), 2.0);
}

TEST_F(RenderSceneTest, DistractorsAreDrawn) {
  const Eigen::Isometry3d pose = test::OpticalInWorld(m_, 0.0, 0.0, 1.0, 0.0);
  RenderSettings s = test::NoiseFree();
  s.distractors.push_back({{5.0, -0.5, 0.0}, {5.4, -0.1, 0.4}, {0.1, 0.1, 0.9}});
  const Image image = Render(pose, s);
  // Its face towards the camera faces away from the sun: ambient light only.
  const Eigen::Vector2i px = PixelOf(pose, {5.0, -0.3, 0.2});
  EXPECT_GT(image.O2(px.x(), px.y()), 0.9 * 255 * s.ambient * (0.9 - 0.1) / std::sqrt(2.0));
  s.distractors.clear();
  const Image without = Render(pose, s);
  EXPECT_LT(without.O2(px.x(), px.y()), 10.0);
}

TEST_F(RenderSceneTest, DistractorsHideFramesInFrontAndAreHiddenBehindWalls) {
  const Eigen::Isometry3d pose = test::OpticalInWorld(m_, 0.0, 0.0, 1.0, 0.0);
  const double x = m_.arena.FacadeX();
  // A grey box just in front of the door's left bar, and a blue one inside the house behind the
  // façade wall between door and window.
  RenderSettings s = test::NoiseFree();
  s.distractors.push_back({{x - 0.3, 2.3, 0.8}, {x - 0.1, 2.7, 1.2}, {0.5, 0.5, 0.5}});
  s.distractors.push_back({{x + 0.5, -0.2, 0.5}, {x + 1.0, 0.2, 1.5}, {0.1, 0.1, 0.9}});
  const Image image = Render(pose, s);
  const Eigen::Vector2i bar = PixelOf(pose, {x, 2.5, 1.0});
  EXPECT_LT(std::abs(image.O1(bar.x(), bar.y())), 3.0) << "the door's bar shows through the box in front of it";
  const Eigen::Vector2i hidden = PixelOf(pose, {x, 0.0, 1.0});
  EXPECT_LT(image.O2(hidden.x(), hidden.y()), 0.0) << "the box behind the wall shows through it";
}

TEST_F(RenderSceneTest, PaintersOrderDrawsWhatTheDepthBufferDraws) {
  // Without distractors the scene is drawn without a depth buffer, its interior clipped to the
  // openings' images and the ground the house hides left out; a box buried under the ground (hidden from every pose) turns the depth
  // buffer on. Seen from outside, beside and above the house, through both openings (also close
  // and oblique), inside the window and in the house, the images must agree but where the depth
  // buffer cannot resolve two interior faces meeting at a corner: a few pixels, which then differ by at most the sun's share of the interior's shading (the faces share their
  // albedo). Drawing a face out of order would repaint whole areas with another colour.
  const double x = m_.arena.FacadeX();
  const std::vector<Eigen::Isometry3d> poses = {
      test::OpticalInWorld(m_, 0.0, 0.0, 1.0, 0.0),          test::OpticalInWorld(m_, 6.0, 4.0, 1.5, -35.0),
      test::OpticalInWorld(m_, 7.0, -8.0, 2.0, 60.0),         test::OpticalInWorld(m_, 8.5, 2.0, 1.0, 0.0),
      test::OpticalInWorld(m_, 8.0, -1.5, 1.5, 10.0, 15.0),   test::OpticalInWorld(m_, x + 0.05, -1.5, 1.5, 20.0),
      test::OpticalInWorld(m_, 12.0, -1.5, 1.5, 180.0),       test::OpticalInWorld(m_, 13.0, 1.0, 1.0, 140.0, -20.0),
      test::OpticalInWorld(m_, 11.0, 0.0, 2.5, 90.0),         test::OpticalInWorld(m_, 2.0, 0.0, 6.0, 0.0, 30.0),
      test::OpticalInWorld(m_, 22.0, 3.0, 1.0, 160.0),       test::OpticalInWorld(m_, x - 0.5, -0.5, 1.2, -40.0),
      test::OpticalInWorld(m_, x - 1.0, 1.0, 0.6, 30.0, -10.0),
      // Beside the house, where it hides the ground beyond it (left out in the painter's order).
      test::OpticalInWorld(m_, 13.0, 10.0, 1.0, -90.0),       test::OpticalInWorld(m_, 14.0, -7.0, 0.5, 100.0, 10.0),
      // A view in which T-junctions between the wall's pieces once left pixels uncovered.
      test::OpticalInWorld(m_, 5.983, -2.750, 0.393, 29.422, -3.723, 9.173)};
  const RenderSettings plain = test::NoiseFree();
  RenderSettings buried = plain;
  buried.distractors.push_back({{x + 2.0, -1.0, -6.0}, {x + 3.0, 1.0, -5.0}, {1.0, 0.0, 0.0}});
  const double shading = 255 * m_.arena.interior_colour.maxCoeff() * plain.sun * plain.exposure + 1.0;
  for (size_t i = 0; i < poses.size(); ++i) {
    const Image painted = Render(poses[i], plain);
    const Image depth = Render(poses[i], buried);
    size_t differ = 0;
    int worst = 0;
    for (size_t k = 0; k < painted.rgb.size(); k += 3) {
      int d = 0;
      for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(int(painted.rgb[k + c]) - int(depth.rgb[k + c])));
      differ += d > 0;
      worst = std::max(worst, d);
    }
    EXPECT_LE(differ, painted.rgb.size() / 3 / 1000) << "pose " << i;
    EXPECT_LE(worst, shading) << "pose " << i;
  }
}

TEST_F(RenderSceneTest, LightingChangesRefillWithTheRightColours) {
  // The ground, the wall and the sky filled in as blocks take bytes found once per lighting. Going
  // from one lighting to another (each parameter alone) and back must give each the image a fresh
  // renderer gives it, from the take-off (ground rows) and near the façade (wall rows).
  const RenderSettings a = test::NoiseFree();
  std::vector<RenderSettings> others(4, a);
  others[0].ambient = 0.35, others[1].sun = 0.25, others[2].exposure = 1.3;
  others[3].sun_direction = Eigen::Vector3d(0.7, 0.3, -1.0);
  for (const Eigen::Isometry3d& pose : {test::OpticalInWorld(m_, 0.0, 0.0, 1.0, 0.0), test::OpticalInWorld(m_, 8.0, -1.5, 1.5, 0.0)}) {
    for (const RenderSettings& b : others) {
      std::string error;
      auto fresh = MakeOsMesaRenderer(m_.arena, m_.camera, &error);
      ASSERT_TRUE(fresh) << error;
      std::vector<uint8_t> fresh_b;
      ASSERT_TRUE(fresh->Render(pose, pose, b, 1, &fresh_b, &error)) << error;
      const Image first_a = Render(pose, a), then_b = Render(pose, b), again_a = Render(pose, a);
      EXPECT_TRUE(first_a.rgb == again_a.rgb);
      EXPECT_TRUE(then_b.rgb == fresh_b);
      EXPECT_FALSE(first_a.rgb == then_b.rgb);
    }
  }
}

TEST_F(RenderSceneTest, ExposureScalesTheImageAndSaturates) {
  const Eigen::Isometry3d pose = test::OpticalInWorld(m_, 0.0, 0.0, 1.0, 0.0);
  RenderSettings s = test::NoiseFree();
  const Image normal = Render(pose, s);
  s.exposure = 1.5;
  const Image bright = Render(pose, s);
  const Eigen::Vector2i wall = PixelOf(pose, {m_.arena.FacadeX(), 0.0, 1.0});
  const Eigen::Vector2i sky = PixelOf(pose, {m_.arena.FacadeX(), 0.0, 3.6});
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(bright.At(wall.x(), wall.y())[c], 1.5 * normal.At(wall.x(), wall.y())[c], 1.5);
    EXPECT_NEAR(bright.At(sky.x(), sky.y())[c], std::min(255.0, 1.5 * 255 * m_.arena.sky_colour[c]), 1.0);
  }
}

TEST_F(RenderSceneTest, OddPosesStillRender) {
  // Straight up, straight down, inside a wall, through the window, far away, upside down.
  const std::vector<Eigen::Isometry3d> poses = {
      test::OpticalInWorld(m_, 0.0, 0.0, 1.0, 0.0, -90.0), test::OpticalInWorld(m_, 0.0, 0.0, 1.0, 0.0, 90.0),
      test::OpticalInWorld(m_, 9.85, 0.0, 1.0, 0.0),        test::OpticalInWorld(m_, 12.0, -1.5, 1.5, 180.0),
      test::OpticalInWorld(m_, -80.0, 5.0, 3.0, 10.0),      test::OpticalInWorld(m_, 2.0, 0.0, 1.0, 0.0, 0.0, 180.0)};
  for (const Eigen::Isometry3d& pose : poses) {
    const Image image = Render(pose, test::NoiseFree());
    EXPECT_EQ(image.rgb.size(), size_t(640 * 360 * 3));
  }
  // Looking straight up from the ground: nothing but sky.
  const Image up = Render(poses[0], test::NoiseFree());
  EXPECT_NEAR(up.At(320, 180)[2], 255 * m_.arena.sky_colour.z(), 1.0);
}

TEST_F(RenderSceneTest, RefusesBadInputs) {
  const Eigen::Isometry3d pose = test::OpticalInWorld(m_, 0.0, 0.0, 1.0, 0.0);
  std::vector<uint8_t> rgb;
  std::string error;
  RenderSettings s;
  EXPECT_FALSE(renderer_->Render(pose, pose, s, 1, nullptr, &error));
  EXPECT_NE(error.find("output"), std::string::npos) << error;

  Eigen::Isometry3d nan_pose = pose;
  nan_pose.translation().x() = std::nan("");
  EXPECT_FALSE(renderer_->Render(nan_pose, pose, s, 1, &rgb, &error));
  EXPECT_NE(error.find("pose"), std::string::npos) << error;
  Eigen::Isometry3d sheared = pose;
  sheared.linear() *= 2.0;
  EXPECT_FALSE(renderer_->Render(pose, sheared, s, 1, &rgb, &error));

  auto refuses = [&](RenderSettings bad, const std::string& word) {
    error.clear();
    EXPECT_FALSE(renderer_->Render(pose, pose, bad, 1, &rgb, &error)) << word;
    EXPECT_NE(error.find(word), std::string::npos) << error;
  };
  RenderSettings bad = s;
  bad.noise_sigma = -1;
  refuses(bad, "noise_sigma");
  bad = s, bad.noise_sigma = std::nan("");
  refuses(bad, "noise_sigma");
  bad = s, bad.motion_blur_samples = 0;
  refuses(bad, "motion_blur_samples");
  bad = s, bad.exposure = -1;
  refuses(bad, "exposure");
  bad = s, bad.sun_direction.setZero();
  refuses(bad, "sun_direction");
  bad = s, bad.distractors.push_back({{1, 1, 1}, {0, 2, 2}, {1, 0, 0}});
  refuses(bad, "distractor");
  // After refusals the renderer still works.
  EXPECT_TRUE(renderer_->Render(pose, pose, s, 1, &rgb, &error)) << error;
  EXPECT_EQ(rgb.size(), size_t(640 * 360 * 3));
  EXPECT_TRUE(renderer_->Render(pose, pose, s, 1, &rgb, nullptr));
}

TEST(RenderFactoryTest, RefusesBadCameras) {
  Models m;
  std::string error;
  CameraModel cam = m.camera;
  cam.width = 0;
  EXPECT_EQ(MakeOsMesaRenderer(m.arena, cam, &error), nullptr);
  EXPECT_NE(error.find("size"), std::string::npos) << error;
  cam = m.camera;
  cam.K(0, 0) = std::nan("");
  EXPECT_EQ(MakeOsMesaRenderer(m.arena, cam, &error), nullptr);
  EXPECT_NE(error.find("K"), std::string::npos) << error;
  // A distortion that folds over inside the image cannot be rendered.
  cam = m.camera;
  cam.D = {-3.0, 0.0, 0.0, 0.0, 0.0};
  EXPECT_EQ(MakeOsMesaRenderer(m.arena, cam, &error), nullptr);
  EXPECT_NE(error.find("distortion"), std::string::npos) << error;
  EXPECT_EQ(MakeOsMesaRenderer(m.arena, cam, nullptr), nullptr);
}

}  // namespace
}  // namespace imav::sim
