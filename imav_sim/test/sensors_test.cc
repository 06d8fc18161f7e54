// Sensor rates, noise statistics and conventions.
#include <gtest/gtest.h>

#include <cmath>

#include "sim_fixture.h"

namespace imav::sim {
namespace {

using test::MakeSim;

TEST(RateSchedule, FiresAtTheNominalRateOnIntegerSteps) {
  RateSchedule camera(30.0, 1000.0);
  std::vector<int64_t> steps;
  for (int64_t s = 0; s <= 1000; ++s) {
    if (camera.Due(s)) steps.push_back(s);
  }
  ASSERT_EQ(steps.size(), 30u);
  EXPECT_EQ(steps[0], 34);  // ceil(1000 / 30)
  EXPECT_EQ(steps[2], 100);
  EXPECT_EQ(steps.back(), 1000);
}

TEST(Sensors, RatesOverOneSecond) {
  auto sim = MakeSim(SimulatorConfig());
  size_t imu = 0, nav = 0, sonar = 0, gt = 0, frames = 0;
  PeriodOutput out;
  while (sim->Now() < 1.0 - 1e-9) {
    sim->RunPeriod(&out);
    imu += out.imu.size();
    nav += out.navdata.size();
    sonar += out.sonar.size();
    gt += out.ground_truth.size();
    frames += out.has_frame;
  }
  EXPECT_EQ(imu, 200u);
  EXPECT_EQ(nav, 50u);
  EXPECT_EQ(sonar, 25u);
  EXPECT_EQ(gt, 100u);
  EXPECT_EQ(frames, 30u);
  EXPECT_NEAR(out.end, 1.0, 1e-12);
}

TEST(Sensors, ImuAtRestMeasuresGravityWithTheConfiguredNoise) {
  SimulatorConfig c;
  c.imu.gyro_turn_on_bias_sigma = c.imu.accel_turn_on_bias_sigma = 0.0;
  c.imu.gyro_bias_random_walk = c.imu.accel_bias_random_walk = 0.0;
  auto sim = MakeSim(c);
  PeriodOutput out;
  test::StepUntil(sim.get(), [] { return false; }, 0.5);  // settle on the skids
  std::vector<ImuSample> samples;
  test::StepUntil(sim.get(), [&] {
    for (const auto& s : out.imu) samples.push_back(s);
    out.Clear();
    return false;
  }, 20.0, &out);
  ASSERT_EQ(samples.size(), 4000u);
  Eigen::Vector3d mean_a = Eigen::Vector3d::Zero(), mean_w = Eigen::Vector3d::Zero();
  for (const auto& s : samples) {
    mean_a += s.linear_acceleration / samples.size();
    mean_w += s.angular_velocity / samples.size();
  }
  double var_w = 0, var_a = 0;
  for (const auto& s : samples) {
    var_w += (s.angular_velocity - mean_w).squaredNorm() / (3.0 * samples.size());
    var_a += (s.linear_acceleration - mean_a).squaredNorm() / (3.0 * samples.size());
  }
  const double sigma_w = c.imu.gyro_noise_density * std::sqrt(c.imu.rate);
  const double sigma_a = c.imu.accel_noise_density * std::sqrt(c.imu.rate);
  // 12000 draws: the sample standard deviation is within about 2 % (3 sigma: 3 / sqrt(2 * 12000)).
  EXPECT_NEAR(std::sqrt(var_w), sigma_w, 0.03 * sigma_w);
  EXPECT_NEAR(std::sqrt(var_a), sigma_a, 0.03 * sigma_a + 1e-4);  // + contact jitter of the resting body
  EXPECT_NEAR(mean_a.z(), c.airframe.gravity, 4 * sigma_a / std::sqrt(4000.0) + 1e-3);
  EXPECT_NEAR(mean_a.head<2>().norm(), 0.0, 6 * sigma_a / std::sqrt(4000.0) + 1e-3);
  EXPECT_NEAR(samples.front().gyro_sigma, sigma_w, 1e-15);
}

TEST(Sensors, ImuSpecificForceInFreeFlightClimb) {
  auto sim = MakeSim(SimulatorConfig());
  ASSERT_TRUE(test::TakeOffAndHover(sim.get()));
  PeriodOutput out;
  test::StepUntil(sim.get(), [] { return false; }, 2.0, &out);
  // Hovering: the specific force is +g along body z on average, with bias and noise.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& s : out.imu) mean += s.linear_acceleration / out.imu.size();
  EXPECT_NEAR(mean.z(), 9.81, 3 * sim->Config().imu.accel_turn_on_bias_sigma + 0.05);
}

TEST(Sensors, SonarReportsOutOfRangeAsInfinities) {
  Sonar sonar(SonarParams(), 1);
  BodyState s;
  s.position.z() = 0.065;
  EXPECT_EQ(sonar.Sample(0, s).range, -std::numeric_limits<double>::infinity());
  s.position.z() = 5.0;
  EXPECT_EQ(sonar.Sample(0, s).range, std::numeric_limits<double>::infinity());
  s.position.z() = 1.0;
  EXPECT_NEAR(sonar.Sample(0, s).range, 1.0, 6 * SonarParams().noise_sigma);
  // Tilted by 20 deg, the slant range grows by 1 / cos.
  s.orientation = Eigen::AngleAxisd(20 * M_PI / 180, Eigen::Vector3d::UnitY());
  EXPECT_NEAR(sonar.Sample(0, s).range, 1.0 / std::cos(20 * M_PI / 180), 6 * SonarParams().noise_sigma);
}

TEST(Sensors, NavdataReportsBodyVelocityAndAttitudeInRep103) {
  auto sim = MakeSim(SimulatorConfig());
  ASSERT_TRUE(test::TakeOffAndHover(sim.get()));
  sim->SetCommand(test::Command(0.5, 0, 0, 0));
  PeriodOutput out;
  test::StepUntil(sim.get(), [] { return false; }, 1.5, &out);
  ASSERT_FALSE(out.navdata.empty());
  const NavdataSample& n = out.navdata.back();
  const BodyState s = sim->TrueState();
  EXPECT_EQ(n.state, FlightState::kFlying);
  EXPECT_GT(n.velocity_body.x(), 0.3);  // flying forward
  EXPECT_NEAR(n.velocity_body.x(), (s.orientation.conjugate() * s.velocity).x(), 0.15);
  EXPECT_GT(n.rpy.y(), 0.0);  // pitched nose down
  EXPECT_NEAR(n.altitude, s.position.z(), 0.05);
  EXPECT_LT(n.battery_percent, 100.0);
}

TEST(Camera, StampIsTheExposureMidTimeWithItsPose) {
  SimulatorConfig c;
  c.render.motion_blur_samples = 3;
  c.render.exposure_time = 0.010;
  auto sim = MakeSim(c);
  ASSERT_TRUE(test::TakeOffAndHover(sim.get()));
  sim->SetCommand(test::Command(0, 0, 0, 1.0));  // turning: the pose changes over the exposure
  PeriodOutput out;
  for (int i = 0; i < 10; ++i) sim->RunPeriod(&out);
  ASSERT_TRUE(out.has_frame);
  EXPECT_NEAR(out.frame.stamp, out.end - 0.005, 1e-12);
  // The frame's pose is the one of 5 ms earlier: the yaw rate times 5 ms behind the current one.
  const Eigen::Matrix3d now = sim->OpticalInWorld().linear(), then = out.frame.optical_in_world.linear();
  const double yaw_rate = (sim->TrueState().orientation * sim->TrueState().angular_velocity).z();
  const double angle = Eigen::AngleAxisd(then.transpose() * now).angle();
  EXPECT_NEAR(angle, std::abs(yaw_rate) * 0.005, 0.1 * std::abs(yaw_rate) * 0.005);
}

TEST(Camera, CutStopsTheFramesButNotTheSensors) {
  SimulatorConfig c;
  c.camera_cut_time = 0.5;
  auto sim = MakeSim(c);
  PeriodOutput out;
  int frames = 0, periods_after_cut = 0;
  while (sim->Now() < 1.0 - 1e-9) {
    sim->RunPeriod(&out);
    frames += out.has_frame;
    if (out.end > 0.5) {
      ++periods_after_cut;
      EXPECT_FALSE(out.has_frame);
      EXPECT_FALSE(out.imu.empty());
    }
  }
  EXPECT_EQ(frames, 15);
  EXPECT_EQ(periods_after_cut, 15);
}

}  // namespace
}  // namespace imav::sim
