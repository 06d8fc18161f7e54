// The image-space rolling shutter and motion blur (render/shutter_remap.h) against a sub-frame
// reference rendering: many Draws of the still camera at sub-frame times, each row of the
// reference taken from the renders at that row's time (rolling shutter) and averaged over its
// exposure (blur). The frames' corners are measured in both images from their anti-aliased edges
// (render_corner_measure.h) and compared; the vignetting, the gain and the SIMD path are checked
// on their own.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

#include "imav_sim/corner_truth.h"
#include "imav_sim/render/shutter_remap.h"
#include "render_corner_measure.h"
#include "render_test_util.h"

namespace imav::sim {
namespace {

using test::Image;
using test::Models;

Eigen::Isometry3d Pose(const Eigen::Isometry3d& reference, const Eigen::Vector3d& omega, const Eigen::Vector3d& velocity,
                       double t) {
  Eigen::Isometry3d p = reference;
  if (omega.norm() > 0) p.linear() = reference.linear() * Eigen::AngleAxisd(omega.norm() * t, omega.normalized()).toRotationMatrix();
  p.translation() += velocity * t;
  return p;
}

// Constant rates from `reference` at t = 0: rotation by `omega` (rad/s, in the optical frame,
// applied on the right) and translation by `velocity` (m/s, world), sampled every `step` over
// [-half, half].
ExposureMotion SteadyMotion(const Eigen::Isometry3d& reference, const Eigen::Vector3d& omega,
                            const Eigen::Vector3d& velocity, double half, double step = 0.001) {
  ExposureMotion m;
  m.reference_time = 0.0;
  m.start = -half;
  m.step = step;
  const int n = static_cast<int>(std::lround(2 * half / step));
  for (int i = 0; i <= n; ++i) m.poses.push_back(Pose(reference, omega, velocity, m.start + i * step));
  return m;
}

struct Case {
  const char* name;
  Eigen::Vector3d omega, velocity;  // optical frame rad/s, world m/s
  double readout, exposure;
};

class ShutterTest : public ::testing::Test {
 protected:
  void SetUp() override {
    settings_ = test::NoiseFree();
    settings_.rolling_shutter_readout = 0.027;
    settings_.exposure_time = 0.010;
    settings_.image_motion_blur = true;
    std::string error;
    RendererOptions options;
    options.margin = RenderMargin(settings_, m_.camera.K(0, 0));
    renderer_ = MakeOsMesaRenderer(m_.arena, m_.camera, options, &error);
    ASSERT_TRUE(renderer_) << error;
    plain_ = MakeOsMesaRenderer(m_.arena, m_.camera, &error);
    ASSERT_TRUE(plain_) << error;
  }

  // The image-space effects: one Draw at the reference pose, developed with the motion.
  Image Fast(const ExposureMotion& motion, const RenderSettings& s) {
    Image image{m_.camera.width, m_.camera.height, {}};
    int slot = 0;
    std::string error;
    const Eigen::Isometry3d drawn = motion.At(motion.reference_time);
    EXPECT_TRUE(renderer_->Draw(drawn, drawn, s, &slot, &error)) << error;
    FrameEffects effects;
    effects.motion = &motion;
    renderer_->Develop(slot, s, effects, 1, &image.rgb);
    return image;
  }

  // The reference: still renders every `dt` over the window; row v is the mean over its exposure
  // (kSub midpoints, each linearly interpolated in time between the two renders around it), or
  // with no exposure the interpolation at its time alone.
  Image Reference(const ExposureMotion& motion, double readout, double exposure, double dt = 0.0005) {
    const int w = m_.camera.width, h = m_.camera.height;
    const double first = RollingShutterRowOffset(0, h, readout) - exposure / 2 - dt;
    const int renders = static_cast<int>(std::ceil((readout + exposure + 2 * dt) / dt)) + 1;
    std::vector<std::vector<uint8_t>> frames(renders);
    const RenderSettings still = test::NoiseFree();
    std::string error;
    for (int j = 0; j < renders; ++j) {
      const Eigen::Isometry3d pose = motion.At(first + j * dt);
      EXPECT_TRUE(plain_->Render(pose, pose, still, 1, &frames[j], &error)) << error;
    }
    const int subs = exposure > 0 ? 40 : 1;
    std::vector<double> row(static_cast<size_t>(w) * 3);
    Image out{w, h, std::vector<uint8_t>(static_cast<size_t>(w) * h * 3)};
    for (int v = 0; v < h; ++v) {
      std::fill(row.begin(), row.end(), 0.0);
      const double tv = RollingShutterRowOffset(v, h, readout);
      for (int k = 0; k < subs; ++k) {
        const double t = tv + (exposure > 0 ? ((k + 0.5) / subs - 0.5) * exposure : 0.0);
        const double x = (t - first) / dt;
        const int j = std::clamp(static_cast<int>(std::floor(x)), 0, renders - 2);
        const double f = x - j;
        const uint8_t* a = frames[j].data() + static_cast<size_t>(v) * w * 3;
        const uint8_t* b = frames[j + 1].data() + static_cast<size_t>(v) * w * 3;
        for (int i = 0; i < w * 3; ++i) row[i] += ((1 - f) * a[i] + f * b[i]) / subs;
      }
      for (int i = 0; i < w * 3; ++i) out.rgb[static_cast<size_t>(v) * w * 3 + i] = static_cast<uint8_t>(std::lround(row[i]));
    }
    return out;
  }

  Models m_;
  RenderSettings settings_;
  std::unique_ptr<Renderer> renderer_, plain_;
};

TEST_F(ShutterTest, MatchesTheSubFrameReference) {
  const Eigen::Isometry3d reference = test::OpticalInWorld(m_, 3.5, -0.8, 1.3, 3.0, 1.0);
  const std::vector<Case> cases = {
      {"yaw 1 rad/s, rolling shutter", {0, -1.0, 0}, {0, 0, 0}, 0.027, 0.0},
      {"pitch 1.5 rad/s, rolling shutter", {-1.5, 0, 0}, {0, 0, 0}, 0.027, 0.0},
      {"yaw 1 rad/s, blur", {0, -1.0, 0}, {0, 0, 0}, 0.0, 0.010},
      {"all axes and 1.2 m/s, rolling shutter and blur", {0.6, -0.8, 0.7}, {1.0, 0.6, -0.3}, 0.027, 0.010},
      {"forward 2 m/s, roll 1 rad/s, rolling shutter and blur", {0, 0, 1.0}, {2.0, 0, 0}, 0.027, 0.010},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    RenderSettings s = settings_;
    s.rolling_shutter_readout = c.readout;
    s.exposure_time = c.exposure;
    s.image_motion_blur = c.exposure > 0;
    const double half = 0.5 * (c.readout + c.exposure) + 0.002;
    const ExposureMotion motion = SteadyMotion(reference, c.omega, c.velocity, half);
    const Image ref = Reference(motion, c.readout, c.exposure);
    Image still{m_.camera.width, m_.camera.height, {}};
    std::string error;
    ASSERT_TRUE(plain_->Render(reference, reference, test::NoiseFree(), 1, &still.rgb, &error)) << error;
    const std::vector<LandmarkTruth> truth = ProjectCornersRollingShutter(
        m_.arena, m_.camera, 0.0, c.readout, [&](double t) { return motion.At(t); });
    // The blur's kernel at most 8 samples (the default) and 4 (the ardrone2 profile's).
    for (const int max_taps : {8, 4}) {
      SCOPED_TRACE(max_taps);
      s.image_motion_blur_max_taps = max_taps;
      const Image fast = Fast(motion, s);
      for (const Landmark* lm : m_.arena.Landmarks()) {
        test::MeasuredFrame a, b, z;
        std::string why;
        ASSERT_TRUE(test::MeasureFrame(fast, m_.camera, lm->id == "door", &a, &why)) << lm->id << ": " << why;
        ASSERT_TRUE(test::MeasureFrame(ref, m_.camera, lm->id == "door", &b, &why)) << lm->id << ": " << why;
        ASSERT_TRUE(test::MeasureFrame(still, m_.camera, lm->id == "door", &z, &why)) << lm->id << ": " << why;
        const LandmarkTruth* t = nullptr;
        for (const LandmarkTruth& x : truth) t = x.id == lm->id ? &x : t;
        ASSERT_NE(t, nullptr);
        double worst = 0, moved = 0, off_truth = 0;
        for (int k = 0; k < 4; ++k) {
          worst = std::max(worst, (a.corners[k] - b.corners[k]).norm());
          moved = std::max(moved, (b.corners[k] - z.corners[k]).norm());
          off_truth = std::max(off_truth, (b.corners[k] - t->raw[k]).norm());
        }
        std::cout << c.name << ", " << max_taps << " taps at most, " << lm->id << ": fast vs reference " << worst
                  << " px, reference vs still " << moved << " px, reference vs truth " << off_truth << " px\n";
        EXPECT_LT(worst, 0.25) << lm->id;
        EXPECT_LT(off_truth, 0.5) << lm->id;
        if (c.readout > 0 && lm->id == "door") {
          EXPECT_GT(moved, 2.0);
        }
      }
      if (c.exposure > 0) {
        // The blur itself: around the frames, the image is the reference's within a grey level or
        // two, where the same frame without blur is off by many.
        RenderSettings sharp_settings = s;
        sharp_settings.image_motion_blur = false;
        const Image sharp = Fast(motion, sharp_settings);
        double fast_err = 0, sharp_err = 0;
        size_t n = 0;
        for (const LandmarkTruth& t : truth) {
          Eigen::Vector2d lo = t.raw[0], hi = t.raw[0];
          for (const auto& p : t.raw) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
          for (int v = std::max(0, int(lo.y()) - 8); v <= std::min(m_.camera.height - 1, int(hi.y()) + 8); ++v) {
            for (int u = std::max(0, int(lo.x()) - 8); u <= std::min(m_.camera.width - 1, int(hi.x()) + 8); ++u) {
              // The bars and their blurred edges: where any of the three shows the frames' colour.
              double colour = 0;
              for (const Image* im : {&fast, &sharp, &ref}) colour = std::max({colour, std::abs(im->O1(u, v)), std::abs(im->O2(u, v))});
              if (colour < 10) continue;
              for (int k = 0; k < 3; ++k) {
                const double r = ref.At(u, v)[k];
                fast_err += std::pow(fast.At(u, v)[k] - r, 2), sharp_err += std::pow(sharp.At(u, v)[k] - r, 2), ++n;
              }
            }
          }
        }
        fast_err = std::sqrt(fast_err / n), sharp_err = std::sqrt(sharp_err / n);
        std::cout << c.name << ", " << max_taps << " taps at most: RMS around the frames, blurred " << fast_err
                  << ", unblurred " << sharp_err << " grey levels\n";
        // Resampling an anti-aliased edge at a shifted phase (the drawn view's grid against each
        // sub-frame's own) differs from drawing it there by up to a quarter of its contrast at single
        // pixels: a floor of a few grey levels RMS on the bars, which the unblurred image shows as
        // well. The blur must never make the image further from the reference, and where it is
        // long (over 3 px: the rotations about the image axes here) it must take away three quarters
        // of the difference at least.
        EXPECT_LE(fast_err, sharp_err);
        const double blur_px = std::hypot(c.omega.x(), c.omega.y()) * c.exposure * m_.camera.K(0, 0);
        if (blur_px > 3.0) {
          EXPECT_LT(fast_err, 0.25 * sharp_err);
        }
      }
    }
  }
}

// A view of random bytes remapped with motion, vignetting, a gain and noise: the AVX2 path (its
// taps computed eight at a time) gives the scalar path's bytes for every sample count.
TEST(ShutterRemapTest, EveryPathGivesTheScalarBytes) {
  Models m;
  DistortionMap map;
  std::string error;
  ASSERT_TRUE(DistortionMap::Build(m.camera, 1.0, &map, &error, 18)) << error;
  std::mt19937 rng(5);
  std::vector<uint8_t> view(static_cast<size_t>(map.pinhole().width) * map.pinhole().height * 4);
  for (uint8_t& b : view) b = static_cast<uint8_t>(rng());
  const Eigen::Isometry3d reference = test::OpticalInWorld(m, 3.0, 0.5, 1.2, -4.0);
  const ExposureMotion motion = SteadyMotion(reference, {2.0, -3.0, 1.0}, {1.0, 0.5, 0.2}, 0.025);
  std::vector<uint16_t> gains;
  MakeGains(VignettingProfile(m.camera, 0.4), 1.7, static_cast<size_t>(m.camera.width) * m.camera.height, &gains);
  const SensorNoise noise(3.0);
  ShutterRemap remap(&map);
  for (int taps : {1, 2, 4, 8}) {
    ShutterFrame f;
    f.drawn = reference;
    f.motion = &motion;
    f.plane = ScenePlane{Eigen::Vector3d::UnitX(), m.arena.FacadeX()};
    f.readout = 0.027;
    f.exposure = 0.02;
    f.max_taps = taps;
    ASSERT_EQ(remap.Plan(f), taps);  // the blur is tens of pixels long
    std::vector<uint8_t> scalar(static_cast<size_t>(m.camera.width) * m.camera.height * 3), other = scalar;
    remap.Apply(view.data(), gains.data(), &noise, 9, scalar.data(), RemapPath::kScalar);
    for (RemapPath path : {RemapPath::kSsse3, RemapPath::kAvx2}) {
      if (!DistortionMap::Supported(path)) continue;  // runs the scalar path: nothing to compare
      std::fill(other.begin(), other.end(), 0);
      remap.Apply(view.data(), gains.data(), &noise, 9, other.data(), path);
      EXPECT_TRUE(scalar == other) << taps << " taps, path " << static_cast<int>(path);
    }
  }
  EXPECT_TRUE(DistortionMap::Supported(RemapPath::kAvx2)) << "this machine compares no SIMD path";
}

// With the camera still and no gain the samples are the lens map's (to its 1/64 pixel), and the
// image the plain remap's but for the rounding of its low bits (at most one grey level).
TEST(ShutterRemapTest, StillCameraSamplesWhereTheLensDoes) {
  Models m;
  DistortionMap map;
  std::string error;
  ASSERT_TRUE(DistortionMap::Build(m.camera, 1.0, &map, &error)) << error;
  ShutterRemap remap(&map);
  ASSERT_EQ(remap.Plan(ShutterFrame{}), 1);
  double worst = 0;
  for (int v = 0; v < m.camera.height; v += 7) {
    for (int u = 0; u < m.camera.width; u += 5) worst = std::max(worst, (remap.Sample(0, u, v) - map.Source(u, v)).norm());
  }
  EXPECT_LE(worst, 1.5 / 64);
  std::mt19937 rng(6);
  std::vector<uint8_t> view(static_cast<size_t>(map.pinhole().width) * map.pinhole().height * 4);
  for (uint8_t& b : view) b = static_cast<uint8_t>(rng() % 64 + 96);
  std::vector<uint16_t> gains;
  MakeGains({}, 1.0, static_cast<size_t>(m.camera.width) * m.camera.height, &gains);
  const SensorNoise noise(2.0);
  std::vector<uint8_t> plain(static_cast<size_t>(m.camera.width) * m.camera.height * 3), effects = plain;
  map.Apply(view.data(), &noise, 3, plain.data());
  remap.Apply(view.data(), gains.data(), &noise, 3, effects.data());
  int most = 0;
  size_t differ = 0;
  for (size_t i = 0; i < plain.size(); ++i) {
    most = std::max(most, std::abs(int(plain[i]) - int(effects[i])));
    differ += plain[i] != effects[i];
  }
  EXPECT_LE(most, 1);
  EXPECT_LT(differ, plain.size() / 20);
}

// A plain grey view: the light falls off as 1 - v (r / r_max)^2 and scales with the gain.
TEST(ShutterRemapTest, VignettingAndGainScaleTheLight) {
  Models m;
  DistortionMap map;
  std::string error;
  ASSERT_TRUE(DistortionMap::Build(m.camera, 1.0, &map, &error)) << error;
  std::vector<uint8_t> view(static_cast<size_t>(map.pinhole().width) * map.pinhole().height * 4, 100);
  ShutterRemap remap(&map);
  remap.Plan(ShutterFrame{});
  const double v = 0.3, gain = 1.5;
  const std::vector<float> profile = VignettingProfile(m.camera, v);
  std::vector<uint16_t> gains;
  MakeGains(profile, gain, profile.size(), &gains);
  std::vector<uint8_t> rgb(profile.size() * 3);
  remap.Apply(view.data(), gains.data(), nullptr, 0, rgb.data());
  const double cx = m.camera.K(0, 2), cy = m.camera.K(1, 2);
  const double r2_max = std::pow(std::max(cx + 0.5, m.camera.width - 0.5 - cx), 2) +
                        std::pow(std::max(cy + 0.5, m.camera.height - 0.5 - cy), 2);
  for (int y = 0; y < m.camera.height; y += 9) {
    for (int x = 0; x < m.camera.width; x += 11) {
      const double r2 = (x - cx) * (x - cx) + (y - cy) * (y - cy);
      const double expected = 100 * gain * (1 - v * r2 / r2_max);
      // The gain's fixed point (1/4096) and the rounding: within one grey level.
      EXPECT_NEAR(rgb[3 * (static_cast<size_t>(y) * m.camera.width + x)], expected, 1.0) << x << ", " << y;
    }
  }
  // Gains saturate below 4.
  MakeGains({}, 10.0, 4, &gains);
  EXPECT_EQ(gains[0], ShutterRemap::kMaxGain);
}

// The homography is exact for every point under a rotation and for points on the plane under any
// motion; off the plane it is off by the parallax.
TEST(ShutterRemapTest, HomographyMovesPointsOfThePlaneExactly) {
  Models m;
  DistortionMap map;
  std::string error;
  ASSERT_TRUE(DistortionMap::Build(m.camera, 1.0, &map, &error)) << error;
  const PinholeView& p = map.pinhole();
  const Eigen::Isometry3d drawn = test::OpticalInWorld(m, 4.0, -1.0, 1.4, 5.0, 2.0);
  const Eigen::Isometry3d at = Pose(drawn, {0.05, -0.03, 0.02}, {0.2, 0.1, -0.05}, 1.0);
  const ScenePlane facade{Eigen::Vector3d::UnitX(), m.arena.FacadeX()};
  auto pixel = [&](const Eigen::Isometry3d& pose, const Eigen::Vector3d& x) {
    const Eigen::Vector3d c = pose.inverse() * x;
    return Eigen::Vector2d(p.fx * c.x() / c.z() + p.cx, p.fy * c.y() / c.z() + p.cy);
  };
  auto moved = [](const Eigen::Matrix3d& h, const Eigen::Vector2d& s) { return (h * s.homogeneous()).hnormalized(); };
  const Eigen::Matrix3d h = MotionHomography(p, drawn, at, facade);
  for (const Eigen::Vector3d& x : {Eigen::Vector3d(10, 1.5, 0.3), Eigen::Vector3d(10, -2, 2.5), Eigen::Vector3d(10, 0, 1)}) {
    EXPECT_LT((moved(h, pixel(at, x)) - pixel(drawn, x)).norm(), 1e-9);
  }
  Eigen::Isometry3d turned = at;
  turned.translation() = drawn.translation();
  const Eigen::Matrix3d r = MotionHomography(p, drawn, turned, std::nullopt);
  for (const Eigen::Vector3d& x : {Eigen::Vector3d(6, 1.5, 0.3), Eigen::Vector3d(40, -2, 2.5)}) {
    EXPECT_LT((moved(r, pixel(turned, x)) - pixel(drawn, x)).norm(), 1e-9);
  }
  // A point 3 m behind the plane, seen from a camera moved 0.2 m sideways at 6 m from it: off by
  // about f * 0.2 * (1/6 - 1/9) pixels.
  const Eigen::Vector3d behind(13, 0.0, 1.0);
  const double off = (moved(h, pixel(at, behind)) - pixel(drawn, behind)).norm();
  EXPECT_GT(off, 2.0);
  EXPECT_LT(off, 15.0);
}

TEST(ShutterRemapTest, MarginCoversTheFastestRotation) {
  RenderSettings s;
  EXPECT_EQ(RenderMargin(s, 564.45), 0);
  s.rolling_shutter_readout = 0.027;
  s.exposure_time = 0.010;
  s.image_motion_blur = true;
  // 1.5 rad/s over half of 37 ms at 564 px: 15.7 px, plus two.
  EXPECT_EQ(RenderMargin(s, 564.45), 18);
}

}  // namespace
}  // namespace imav::sim
