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

namespace imav::sim {
namespace {

BodyState Still(double z) {
  BodyState s;
  s.position = Eigen::Vector3d(1.0, 2.0, z);
  return s;
}

// Each unit draws its own figures within the spread, from the seed; none without a spread.
TEST(ArDroneImu, EachUnitItsOwnFiguresWithinTheSpread) {
  ImuParams nominal;
  nominal.unit_spread = 0.3;
  nominal.vibration_gyro = 0.02;
  std::vector<double> gyro;
  for (uint64_t seed = 1; seed <= 200; ++seed) {
    const Imu unit(nominal, seed);
    const ImuParams& u = unit.Unit();
    for (const auto& [mine, nom] : {std::pair{u.gyro_noise_density, nominal.gyro_noise_density},
                                    std::pair{u.accel_noise_density, nominal.accel_noise_density},
                                    std::pair{u.gyro_bias_random_walk, nominal.gyro_bias_random_walk},
                                    std::pair{u.accel_turn_on_bias_sigma, nominal.accel_turn_on_bias_sigma},
                                    std::pair{u.vibration_gyro, nominal.vibration_gyro}}) {
      EXPECT_GE(mine, 0.7 * nom - 1e-15);
      EXPECT_LE(mine, 1.3 * nom + 1e-15);
    }
    gyro.push_back(u.gyro_noise_density / nominal.gyro_noise_density);
  }
  // Uniform in [0.7, 1.3]: the extremes are reached (200 draws: within 0.03 of them).
  EXPECT_LT(*std::min_element(gyro.begin(), gyro.end()), 0.73);
  EXPECT_GT(*std::max_element(gyro.begin(), gyro.end()), 1.27);
  const Imu a(nominal, 7), b(nominal, 7), c(nominal, 8);
  EXPECT_EQ(a.Unit().gyro_noise_density, b.Unit().gyro_noise_density);
  EXPECT_NE(a.Unit().gyro_noise_density, c.Unit().gyro_noise_density);
  const ImuParams plain;
  EXPECT_EQ(Imu(plain, 7).Unit().gyro_noise_density, plain.gyro_noise_density);
}

// A sample read at 50 Hz from a sensor that samples at 200 Hz carries the 200 Hz noise.
TEST(ArDroneImu, ASampleCarriesItsInternalRatesNoise) {
  ImuParams p;
  p.rate = 50.0;
  p.internal_rate = 200.0;
  Imu imu(p, 3);
  const ImuSample s = imu.Sample(0.02, Still(0.1), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 9.81);
  EXPECT_DOUBLE_EQ(s.gyro_sigma, p.gyro_noise_density * std::sqrt(200.0));
  EXPECT_DOUBLE_EQ(s.accel_sigma, p.accel_noise_density * std::sqrt(200.0));
}

// Rotor vibration: a sinusoid at the blade-passing frequency while the motors turn, none
// otherwise; at 50 Hz, 110 Hz shows as its 10 Hz alias with the full amplitude.
TEST(ArDroneImu, VibrationWhileTheMotorsTurnAliasedAtTheSampleRate) {
  ImuParams p;
  p.rate = 50.0;
  p.gyro_noise_density = p.accel_noise_density = 0.0;
  p.gyro_bias_random_walk = p.accel_bias_random_walk = 0.0;
  p.gyro_turn_on_bias_sigma = p.accel_turn_on_bias_sigma = 0.0;
  p.vibration_accel = 0.8;
  p.vibration_gyro = 0.02;
  p.vibration_frequency = 110.0;
  Imu imu(p, 5);
  const Eigen::Vector3d g(0, 0, 9.81);
  double peak = 0.0, crossings = 0.0, before = 0.0;
  for (int k = 1; k <= 500; ++k) {  // 10 s
    const double t = k / 50.0;
    const ImuSample on = imu.Sample(t, Still(1.0), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 9.81, true);
    const double ax = on.linear_acceleration.x();
    peak = std::max(peak, std::abs(ax));
    if (k > 1 && (ax > 0) != (before > 0)) ++crossings;
    before = ax;
    EXPECT_LE(on.angular_velocity.cwiseAbs().maxCoeff(), 0.02 + 1e-12);
  }
  EXPECT_NEAR(peak, 0.8, 0.05);            // the alias keeps the amplitude
  EXPECT_NEAR(crossings / 10.0, 2 * 10.0, 2.0);  // 10 Hz: 20 zero crossings a second
  const ImuSample off = imu.Sample(10.02, Still(0.1), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 9.81, false);
  EXPECT_EQ(off.linear_acceleration, g);
}

// The ultrasound over solids: the floor far from them, a wide box's top when it fills the cone's
// footprint, and over an edge (a 20 cm sill in a 52 cm footprint at 1.5 m) the nearer surface or,
// half of the time, no echo.
TEST(ArDroneSonar, EchoesFromSolidsAndOverEdgesFromTheNearerOrNone) {
  SonarParams p;
  p.noise_sigma = 0.0;
  p.solids = true;
  p.edge_dropout = 0.5;
  const Box sill{"sill", Eigen::Vector3d(2.0, -1.0, 0.0), Eigen::Vector3d(2.2, 1.0, 1.0)};
  const Box table{"table", Eigen::Vector3d(5.0, -1.0, 0.0), Eigen::Vector3d(7.0, 1.0, 0.8)};
  Sonar sonar(p, 1, {sill, table});
  BodyState s = Still(1.5);
  s.position.y() = 0.0;
  s.position.x() = 0.5;
  EXPECT_NEAR(sonar.Sample(0, s).range, 1.5, 1e-12);  // floor only (the sill 1.24 m off)
  s.position.x() = 6.0;
  EXPECT_NEAR(sonar.Sample(0, s).range, 0.7, 1e-12);  // the table fills the footprint: no edge
  for (const double x : {2.1, 2.25}) {                // over the sill, and 5 cm past its edge
    s.position.x() = x;
    int none = 0;
    for (int i = 0; i < 400; ++i) {
      const double r = sonar.Sample(0, s).range;
      if (std::isinf(r)) {
        ++none;
      } else {
        EXPECT_NEAR(r, 0.5, 1e-12) << x;  // the first echo: the sill's top
      }
    }
    EXPECT_NEAR(none, 200, 4 * std::sqrt(100.0)) << x;  // binomial(400, 0.5)
  }
  SonarParams floor_only;
  floor_only.noise_sigma = 0.0;
  EXPECT_NEAR(Sonar(floor_only, 1, {sill}).Sample(0, s).range, 1.5, 1e-12);  // solids off: as before
}

// The on-board velocity's noise grows with height: twice as large at velocity_noise_height.
TEST(ArDroneNavdata, VelocityNoiseGrowsWithHeight) {
  NavdataParams p;
  p.velocity_noise_sigma = 0.03;
  p.velocity_bias_random_walk = 0.0;
  p.velocity_noise_height = 2.0;
  const auto spread = [&](double z) {
    Navdata nav(p, 11);
    OnboardEstimator est(p, 11);
    double sum2 = 0.0;
    const int n = 4000;
    for (int i = 0; i < n; ++i) {
      const NavdataSample s = nav.Sample(i * 0.02, Still(z), FlightState::kHovering, est, ImuSample{}, 100.0);
      sum2 += s.velocity_body.squaredNorm() / 3.0;
    }
    return std::sqrt(sum2 / n);
  };
  const double low = spread(0.0), high = spread(2.0);
  EXPECT_NEAR(low, 0.03, 0.03 * 4 / std::sqrt(2.0 * 12000));
  EXPECT_NEAR(high / low, 2.0, 0.05);
}

}  // namespace
}  // namespace imav::sim
