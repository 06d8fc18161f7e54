// The camera as it really is, on the simulator's side: the true lens drawn per flight, the
// auto-exposure's lag, the rolling shutter's stamps and corner truth, and one seed repeating a
// flight with every effect on, images included.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "imav_sim/camera_effects.h"
#include "imav_sim/sensor_link.h"
#include "imav_sim/sensor_profile.h"
#include "sim_fixture.h"

namespace imav::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

TEST(TrueLensTest, NominalIsTheCalibrationAndDriverThePublishedOne) {
  const test::World& w = test::SharedWorld();
  LensParams p;
  const TrueLens nominal = DrawTrueLens(w.camera, w.mount, p, 3);
  EXPECT_EQ(nominal.camera.K, w.camera.K);
  EXPECT_EQ(nominal.camera.D, w.camera.D);
  EXPECT_TRUE(nominal.mount.BaseToOptical().isApprox(w.mount.BaseToOptical(), 0.0));
  p.kind = LensParams::Kind::kDriver;
  const TrueLens driver = DrawTrueLens(w.camera, w.mount, p, 3);
  EXPECT_NEAR(driver.camera.K(0, 0), 569.88, 0.005);
  EXPECT_NEAR(driver.camera.K(1, 1), 568.01, 0.005);
  EXPECT_NEAR(driver.camera.K(0, 2), 331.40, 0.005);
  EXPECT_NEAR(driver.camera.K(1, 2), 135.88, 0.005);
  EXPECT_NEAR(driver.camera.D[0], -0.5266, 5e-5);
  EXPECT_NEAR(driver.camera.D[1], 0.2744, 5e-5);
  EXPECT_NEAR(driver.camera.D[2], 0.0211, 5e-5);
  EXPECT_NEAR(driver.camera.D[3], -0.0064, 5e-5);
  EXPECT_EQ(driver.camera.width, w.camera.width);
  // 58 px of cy at fy 568 is about 6 degrees of pitch.
  EXPECT_NEAR(std::atan((w.camera.K(1, 2) - driver.camera.K(1, 2)) / driver.camera.K(1, 1)) / kDeg, 5.9, 0.1);
  LensParams::Kind kind;
  EXPECT_TRUE(ParseLensKind("driver_published", &kind) && kind == LensParams::Kind::kDriver);
  EXPECT_FALSE(ParseLensKind("driver", &kind));
}

TEST(TrueLensTest, DrawnLensesStayWithinTheirBoundsAndFillThem) {
  const test::World& w = test::SharedWorld();
  LensParams p;
  p.kind = LensParams::Kind::kDrawn;
  double most[7] = {0, 0, 0, 0, 0, 0, 0};
  for (uint64_t seed = 1; seed <= 300; ++seed) {
    const TrueLens t = DrawTrueLens(w.camera, w.mount, p, seed);
    const double fx = t.camera.K(0, 0) / w.camera.K(0, 0) - 1, fy = t.camera.K(1, 1) / w.camera.K(1, 1) - 1;
    const double cx = t.camera.K(0, 2) - w.camera.K(0, 2), cy = t.camera.K(1, 2) - w.camera.K(1, 2);
    const double k1 = t.camera.D[0] - w.camera.D[0];
    const Eigen::Vector3d rpy =
        RollPitchYaw(w.mount.base_to_camera_link.linear().transpose() * t.mount.base_to_camera_link.linear());
    const double err[7] = {fx / p.focal_error, fy / p.focal_error, cx / p.centre_error, cy / p.centre_error,
                           k1 / p.k1_error, rpy.y() / p.mount_error, rpy.z() / p.mount_error};
    for (int i = 0; i < 7; ++i) {
      EXPECT_LE(std::abs(err[i]), 1.0 + 1e-9) << "seed " << seed << " quantity " << i;
      most[i] = std::max(most[i], std::abs(err[i]));
    }
    EXPECT_EQ(t.camera.D[1], w.camera.D[1]);
    EXPECT_TRUE(t.mount.base_to_camera_link.translation() == w.mount.base_to_camera_link.translation());
    // The rest of the mount is untouched.
    EXPECT_TRUE(t.mount.camera_link_to_optical.isApprox(w.mount.camera_link_to_optical, 0.0));
  }
  // Uniform draws: 300 of them leave no more than (1 - 0.95)^300 of a chance to stay within 95 %.
  for (int i = 0; i < 7; ++i) EXPECT_GT(most[i], 0.95) << "quantity " << i;
  const TrueLens a = DrawTrueLens(w.camera, w.mount, p, 7), b = DrawTrueLens(w.camera, w.mount, p, 7),
                 c = DrawTrueLens(w.camera, w.mount, p, 8);
  EXPECT_EQ(a.camera.K, b.camera.K);
  EXPECT_NE(a.camera.K, c.camera.K);
}

// A scene whose mean luma is `luma` under gain 1 (the gain multiplies it, as the renderer's does).
std::vector<uint8_t> Scene(double luma, double gain) {
  return std::vector<uint8_t>(640 * 360 * 3, static_cast<uint8_t>(std::clamp(std::lround(luma * gain), 0L, 255L)));
}

TEST(AutoExposureTest, FollowsTheSceneWithItsTimeConstant) {
  AutoExposureParams p;
  p.enabled = true;
  p.target = 120;
  p.time_constant = 0.3;
  AutoExposure ae(p, 30.0);
  EXPECT_EQ(ae.Gain(), 1.0);
  // A scene twice too dark for the target: the log gain closes on log 2 as 1 - exp(-t / tau)
  // (63 % of the way after one time constant, 9 frames), but for the rounding of the frame's bytes
  // (half a grey level in 60, under 1 % of the gain).
  const double share = 1 - std::exp(-1.0 / (30.0 * p.time_constant));
  double expected_log = 0;
  for (int k = 1; k <= 30; ++k) {
    const std::vector<uint8_t> frame = Scene(60, ae.Gain());
    const double measured = AutoExposure::MeanLuma(frame, 640, 360);
    expected_log += share * (std::log(120.0) - std::log(measured));
    ae.Observe(frame, 640, 360);
    EXPECT_NEAR(std::log(ae.Gain()), expected_log, 1e-12);
    EXPECT_NEAR(std::log(ae.Gain()), std::log(2.0) * (1 - std::pow(1 - share, k)), 0.01) << k;
  }
  // Clamped: a black scene takes it to max_gain and no further.
  for (int k = 0; k < 200; ++k) ae.Observe(Scene(0, ae.Gain()), 640, 360);
  EXPECT_EQ(ae.Gain(), p.max_gain);
  for (int k = 0; k < 200; ++k) ae.Observe(Scene(250, 1.0), 640, 360);
  EXPECT_EQ(ae.Gain(), p.min_gain);
  // Disabled, it never moves.
  p.enabled = false;
  AutoExposure off(p, 30.0);
  off.Observe(Scene(10, 1.0), 640, 360);
  EXPECT_EQ(off.Gain(), 1.0);
}

TEST(RollingShutterTest, RowTimesSpreadOverTheReadoutAroundTheStamp) {
  EXPECT_DOUBLE_EQ(RollingShutterRowOffset(0, 360, 0.027), -0.0135);
  EXPECT_DOUBLE_EQ(RollingShutterRowOffset(359, 360, 0.027), 0.0135);
  EXPECT_DOUBLE_EQ(RollingShutterRowOffset(179.5, 360, 0.027), 0.0);
  EXPECT_DOUBLE_EQ(RollingShutterRowOffset(100, 360, 0.0), 0.0);
}

SimulatorConfig Ardrone2Camera(uint64_t seed) {
  SimulatorConfig c;
  LinkParams link;
  std::string error;
  EXPECT_TRUE(ApplySensorProfile("ardrone2", &c, &link, &error)) << error;
  c.seed = seed;
  c.command_latency = 0.0;  // the camera alone
  return c;
}

TEST(CameraEffectsSimTest, IdealFramesAreStampedAndProjectedAsEver) {
  SimulatorConfig c;
  ASSERT_EQ(ValidateConfig(c), "");
  auto sim = test::MakeSim(c);
  PeriodOutput out;
  sim->Takeoff();
  for (int k = 0; k < 160; ++k) {
    if (k == 120) sim->SetCommand(test::Command(0.5, 0.0, 0.0, 0.8));
    sim->RunPeriod(&out);
    ASSERT_TRUE(out.has_frame);
    const CameraFrame& f = out.frame;
    EXPECT_TRUE(f.motion.poses.empty());
    EXPECT_EQ(f.stamp, out.end);  // the camera instant, as without the effects
    const std::vector<LandmarkTruth> truth = ProjectCorners(test::SharedWorld().arena, sim->Camera(), f.optical_in_world);
    ASSERT_EQ(truth.size(), f.corners.size());
    for (size_t i = 0; i < truth.size(); ++i) EXPECT_TRUE(truth[i].raw == f.corners[i].raw);
  }
  EXPECT_EQ(sim->TrueCamera().K, sim->Camera().K);
}

TEST(CameraEffectsSimTest, RollingShutterFramesAreStampedAtTheirMiddleRow) {
  const SimulatorConfig c = Ardrone2Camera(4);
  ASSERT_EQ(ValidateConfig(c), "");
  auto sim = test::MakeSim(c);
  const double window = c.render.rolling_shutter_readout + c.render.exposure_time;  // 37 ms
  PeriodOutput out;
  sim->Takeoff();
  double yaw_rate = 0;
  for (int k = 0; k < 200; ++k) {
    if (k == 120) sim->SetCommand(test::Command(0.5, 0.0, 0.0, 0.8));
    sim->RunPeriod(&out);
    ASSERT_TRUE(out.has_frame);
    const CameraFrame& f = out.frame;
    // The window ends at the camera instant (the period's end); the stamp is its middle.
    EXPECT_NEAR(f.motion.start + f.motion.step * (f.motion.poses.size() - 1), out.end, 1e-9);
    EXPECT_NEAR(out.end - f.stamp, std::ceil(window / 0.002 - 1e-9) * 0.001, 1e-9);  // whole steps of 1 ms
    EXPECT_EQ(f.motion.reference_time, f.stamp);
    EXPECT_TRUE(f.motion.At(f.stamp).isApprox(f.optical_in_world, 1e-12));
    yaw_rate = std::max(yaw_rate, std::abs(sim->TrueState().angular_velocity.z()));
    if (k < 150) continue;
    // Each corner is where its own row's pose projects it through the true lens.
    for (const LandmarkTruth& t : f.corners) {
      for (int i = 0; i < 4; ++i) {
        if (!t.valid[i]) continue;
        const Landmark* lm = t.id == "door" ? &test::SharedWorld().arena.door : &test::SharedWorld().arena.window;
        const double when = f.stamp + RollingShutterRowOffset(t.raw[i].y(), 360, c.render.rolling_shutter_readout);
        Eigen::Vector2d px;
        ASSERT_TRUE(sim->TrueCamera().Project(f.motion.At(when).inverse() * lm->outer_corners[i], &px));
        EXPECT_LT((px - t.raw[i]).norm(), 1e-6);
      }
    }
  }
  EXPECT_GT(yaw_rate, 0.5);  // the turn was under way: the row times matter
}

TEST(CameraEffectsSimTest, ImagesComeThroughTheTrueLensAndMount) {
  const SimulatorConfig c = Ardrone2Camera(11);
  auto sim = test::MakeSim(c);
  const TrueLens lens = DrawTrueLens(test::SharedWorld().camera, test::SharedWorld().mount, c.lens, c.seed);
  EXPECT_EQ(sim->TrueCamera().K, lens.camera.K);
  EXPECT_NE(sim->TrueCamera().K, sim->Camera().K);
  EXPECT_EQ(sim->Camera().K, test::SharedWorld().camera.K);  // what is published
  EXPECT_TRUE(sim->OpticalInWorld().isApprox(sim->TrueState().BaseInWorld() * lens.mount.BaseToOptical(), 1e-12));
}

// FNV-1a over bytes.
uint64_t Hash(const std::vector<uint8_t>& bytes) {
  uint64_t h = 1469598103934665603ull;
  for (uint8_t b : bytes) h = (h ^ b) * 1099511628211ull;
  return h;
}

std::vector<uint64_t> FlyAndHash(uint64_t seed, std::vector<double>* gains) {
  const SimulatorConfig c = Ardrone2Camera(seed);
  const test::World& w = test::SharedWorld();
  const TrueLens lens = DrawTrueLens(w.camera, w.mount, c.lens, c.seed);
  std::string error;
  RendererOptions options;
  options.margin = RenderMargin(c.render, lens.camera.K(0, 0));
  auto renderer = MakeOsMesaRenderer(w.arena, lens.camera, options, &error);
  EXPECT_TRUE(renderer) << error;
  Simulator sim(w.arena, w.camera, w.mount, c, std::move(renderer));
  std::vector<uint64_t> hashes;
  PeriodOutput out;
  sim.Takeoff();
  for (int k = 0; k < 45; ++k) {
    if (k == 20) sim.SetCommand(test::Command(0.8, 0.3, 0.0, 0.6));
    sim.RunPeriod(&out);
    EXPECT_TRUE(out.frame.rendered) << out.frame.render_error;
    hashes.push_back(Hash(out.frame.rgb));
    gains->push_back(sim.ExposureGain());
  }
  return hashes;
}

TEST(CameraEffectsSimTest, EveryEffectRepeatsBitForBitWithTheSeed) {
  std::vector<double> ga, gb, gc;
  const std::vector<uint64_t> a = FlyAndHash(5, &ga), b = FlyAndHash(5, &gb), c = FlyAndHash(6, &gc);
  EXPECT_EQ(a, b);
  EXPECT_EQ(ga, gb);
  EXPECT_NE(a, c);
  // A new simulation starts its exposure afresh, and the exposure moved during the flight.
  EXPECT_NE(ga.front(), 1.0);
  EXPECT_GT(std::abs(std::log(ga.back() / ga.front())), 0.01);
}

}  // namespace
}  // namespace imav::sim
