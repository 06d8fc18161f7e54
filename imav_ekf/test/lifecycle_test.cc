// Initialisation, gating, loss and recovery, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "imav_common/so3.h"
#include "imav_ekf/attitude_init.h"
#include "imav_ekf/filter.h"
#include "synthetic.h"

namespace imav::ekf {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

PoseMeasurement PoseOf(const NominalState& x, double t, double sigma_p = 0.05, double sigma_th = 0.02) {
  PoseMeasurement m;
  m.t = t;
  m.p = x.p;
  m.q = x.q;
  m.cov.setZero();
  m.cov.diagonal() << Eigen::Vector3d::Constant(sigma_p * sigma_p), Eigen::Vector3d::Constant(sigma_th * sigma_th);
  return m;
}

// A drone standing still, tilted: IMU at rest with the noise model, no biases.
struct Standing {
  NominalState truth;
  std::mt19937_64 rng{21};
  ImuSample Sample(double t) {
    std::normal_distribution<double> n(0.0, 1.0);
    const ImuNoise noise;
    const double s = std::sqrt(200.0);
    ImuSample imu;
    imu.t = t;
    imu.gyro = Eigen::Vector3d(n(rng), n(rng), n(rng)) * noise.gyro_noise_density * s;
    imu.accel = truth.q.conjugate() * Eigen::Vector3d(0, 0, 9.81) +
                Eigen::Vector3d(n(rng), n(rng), n(rng)) * noise.accel_noise_density * s;
    return imu;
  }
};

TEST(Lifecycle, UninitialisedUntilTheFirstPoseThenLevelledFromTheAccelerometer) {
  Standing drone;
  drone.truth.p = Eigen::Vector3d(0.0, 0.0, 0.05);
  drone.truth.q = LevelledAttitude(Eigen::Vector3d(-0.5, 0.9, 9.75), 0.7);  // some tilt, yaw 0.7
  Ekf ekf{FilterParams{}};
  for (int k = 0; k < 100; ++k) ekf.AddImu(drone.Sample(1.0 + 0.005 * k));
  EXPECT_EQ(ekf.state(), FilterState::kUninitialised);
  // The pose's own roll and pitch are off by 0.05 rad: the accelerometer's must win.
  PoseMeasurement m = PoseOf(drone.truth, 1.3);
  m.q = (drone.truth.q * ExpQ(Eigen::Vector3d(0.05, -0.05, 0.0))).normalized();
  EXPECT_EQ(ekf.AddPose(m).result, InputResult::kInitialised);
  EXPECT_EQ(ekf.state(), FilterState::kRunning);
  EXPECT_NE(ekf.state_reason().find("accelerometer at rest"), std::string::npos) << ekf.state_reason();
  const Estimate e = ekf.estimate();
  const Eigen::Vector3d dth = LogQ(e.x.q.conjugate() * drone.truth.q);
  // Roll/pitch from 40 averaged samples: per axis accel_noise_density * sqrt(200) / sqrt(40) / g
  // (3.6e-3 rad with the defaults); the tilt error, two axes, within three of that.
  const double axis_sigma = ImuNoise{}.accel_noise_density * std::sqrt(200.0) / std::sqrt(40.0) / 9.81;
  EXPECT_LT(std::hypot(dth.x(), dth.y()), 3.0 * std::sqrt(2.0) * axis_sigma);
  EXPECT_NEAR(YawOf(e.x.q), YawOf(m.q), 0.06);  // yaw from the pose (its tilt error leaks a little)
  EXPECT_LT((e.x.p - drone.truth.p).norm(), 0.01);  // from the pose, then 0.2 s of dead reckoning at rest
}

TEST(Lifecycle, InFlightTheAttitudeComesFromThePose) {
  const test::Run run = test::MakeRun(1.0, test::SensorConfig{}, 8);
  Ekf ekf{FilterParams{}};
  for (const test::Event& e : run.events) {
    const InputReport r = test::Feed(ekf, e);
    if (r.result == InputResult::kInitialised) {
      EXPECT_NE(r.message.find("not at rest"), std::string::npos) << r.message;
      return;
    }
  }
  FAIL() << "never initialised";
}

// A steady flight at 0.7 m/s is still to the IMU alone: the on-board velocity tells the two apart,
// and gives the filter its velocity (a re-initialisation in flight after a loss).
TEST(Lifecycle, ASteadyFlightIsNotRestAndTheVelocityComesFromOnBoard) {
  Standing drone;
  drone.truth.q = LevelledAttitude(Eigen::Vector3d(0.0, 0.0, 9.81), 0.4);
  const Eigen::Vector3d v_world(0.7 * std::cos(0.4), 0.7 * std::sin(0.4), 0.0);
  const Eigen::Vector3d v_body = drone.truth.q.conjugate() * v_world;
  for (const bool moving : {true, false}) {
    Ekf ekf{FilterParams{}};
    for (int k = 0; k < 100; ++k) {
      const double t = 1.0 + 0.005 * k;
      ekf.AddImu(drone.Sample(t));
      if (k % 4 == 0) ekf.AddVelocity({t, moving ? v_body : Eigen::Vector3d::Zero()});
    }
    drone.truth.p = Eigen::Vector3d(2.0, 0.0, 1.0);
    EXPECT_EQ(ekf.AddPose(PoseOf(drone.truth, 1.45)).result, InputResult::kInitialised);
    const Estimate e = ekf.estimate();
    if (moving) {
      EXPECT_NE(ekf.state_reason().find("velocity from the on-board estimate"), std::string::npos)
          << ekf.state_reason();
      // Within three of its own sigmas of the truth (hypot(0.1, 0.02) m/s per axis).
      EXPECT_LT((e.x.v - v_world).norm(), 3 * std::hypot(0.1, 0.02)) << e.x.v.transpose();
      EXPECT_NEAR(std::sqrt(e.P(kV, kV)), std::hypot(0.1, 0.02), 0.05);
    } else {
      EXPECT_NE(ekf.state_reason().find("accelerometer at rest"), std::string::npos) << ekf.state_reason();
      EXPECT_LT(e.x.v.norm(), 0.05);
    }
  }
}

// Every gross outlier (2 m off in a random direction, or 30 deg about a random axis) is rejected;
// the filter keeps running and accurate.
TEST(Lifecycle, GrossOutliersAreRejectedEveryTime) {
  test::SensorConfig cfg;
  test::Run run = test::MakeRun(10.0, cfg, 9);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  int outliers = 0, pose_index = 0;
  std::vector<bool> is_outlier;
  for (test::Event& e : run.events) {
    if (e.kind != test::Event::kPose) continue;
    const bool outlier = e.pose.t > 2.0 && ++pose_index % 7 == 0;
    is_outlier.push_back(outlier);
    if (!outlier) continue;
    const Eigen::Vector3d dir = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
    if (++outliers % 2 == 0) {
      e.pose.p += 2.0 * dir;
    } else {
      e.pose.q = (ExpQ(dir * 30.0 * M_PI / 180.0) * e.pose.q).normalized();
    }
  }
  Ekf ekf(test::MatchingParams(cfg));
  size_t pose_seen = 0, k = 0;
  int rejected_outliers = 0;
  for (const test::Event& e : run.events) {
    const InputReport r = test::Feed(ekf, e);
    if (e.kind == test::Event::kPose && is_outlier[pose_seen++]) {
      EXPECT_EQ(r.result, InputResult::kApplied);
      EXPECT_FALSE(r.accepted) << "outlier at " << e.pose.t;
      rejected_outliers += !r.accepted;
    }
    if (e.kind == test::Event::kImu) {
      const test::Truth& truth = run.truth[k++];
      if (truth.t > 2.0) {
        ASSERT_EQ(ekf.state(), FilterState::kRunning);
        EXPECT_LT(test::Error9(ekf.estimate().x, truth.x).head<3>().norm(), 0.15);
      }
    }
  }
  EXPECT_GT(outliers, 30);
  EXPECT_EQ(rejected_outliers, outliers);
  EXPECT_GE(ekf.counters().updates.rejected[0], static_cast<uint32_t>(outliers));
}

// 5 s without any landmark (no pose): the filter keeps running on the IMU (and on the sonar and
// the on-board velocity when fused), stays consistent, and is back to pose accuracy within 1 s of
// the first pose after the gap.
TEST(Lifecycle, RecoversAfterFiveSecondsWithoutLandmarks) {
  for (bool other_inputs : {true, false}) {
    test::SensorConfig cfg;
    cfg.no_pose_from = 5.0;
    cfg.no_pose_to = 10.0;
    if (!other_inputs) cfg.altitude_rate = cfg.velocity_rate = 0.0;
    const test::Run run = test::MakeRun(13.0, cfg, 10);
    Ekf ekf(test::MatchingParams(cfg));
    int in_gap = 0, within = 0;
    double sigma_max = 0.0, sigma_before = 0.0;
    test::Drive(ekf, run, [&](const test::Truth& truth, const Ekf& f) {
      if (truth.t < 2.0) return;
      ASSERT_EQ(f.state(), FilterState::kRunning) << "t " << truth.t << ": " << f.state_reason();
      const Estimate e = f.estimate();
      const Eigen::Matrix<double, 9, 1> err = test::Error9(e.x, truth.x);
      if (truth.t < 5.0) sigma_before = PositionSigmaMax(e.P);
      if (truth.t >= 5.0 && truth.t < 10.1) {
        for (int i = 0; i < 9; ++i) within += std::abs(err(i)) <= 3.0 * std::sqrt(e.P(i, i));
        in_gap += 9;
        sigma_max = std::max(sigma_max, PositionSigmaMax(e.P));
      }
      if (truth.t > 11.1) {
        EXPECT_LT(err.head<3>().norm(), 0.1) << "t " << truth.t;
        EXPECT_LT(PositionSigmaMax(e.P), 0.05) << "t " << truth.t;
      }
    });
    std::printf("%s: position sigma %.3f m before the gap, %.3f m at most in it, %.1f %% within 3 sigma\n",
                other_inputs ? "IMU + sonar + velocity" : "IMU only", sigma_before, sigma_max, 100.0 * within / in_gap);
    EXPECT_GE(within, 0.95 * in_gap);
    EXPECT_GT(sigma_max, 1.5 * sigma_before);  // the gap was real: the uncertainty grew
  }
}

// A run of poses far from the estimate (a consistent 3 m jump: a wrong landmark association)
// makes the filter declare itself LOST after lost_after_pose_rejections; the next valid pose
// re-initialises it, keeping the bias estimates.
TEST(Lifecycle, LostAfterConsecutiveRejectionsThenReinitialisedByTheNextPose) {
  test::SensorConfig cfg;
  const test::Run run = test::MakeRun(8.0, cfg, 12);
  const FilterParams params = test::MatchingParams(cfg);
  Ekf ekf(params);
  bool lost = false, reinitialised = false;
  Eigen::Vector3d bg_before_loss = Eigen::Vector3d::Zero();
  size_t k = 0;
  for (test::Event e : run.events) {
    if (e.kind == test::Event::kPose && e.pose.t >= 4.0 && !lost) e.pose.p.x() += 3.0;
    if (e.kind == test::Event::kImu && ekf.state() == FilterState::kRunning) bg_before_loss = ekf.estimate().x.bg;
    const InputReport r = test::Feed(ekf, e);
    if (!lost && ekf.state() == FilterState::kLost) {
      lost = true;
      EXPECT_NE(ekf.state_reason().find("consecutive poses failed the gate"), std::string::npos);
      EXPECT_EQ(ekf.counters().resets, 1u);
    }
    if (lost && !reinitialised && r.result == InputResult::kInitialised) {
      reinitialised = true;
      EXPECT_NE(r.message.find("re-initialised"), std::string::npos) << r.message;
      EXPECT_LT((ekf.estimate().x.bg - bg_before_loss).norm(), 1e-3);  // biases survive
    }
    if (e.kind == test::Event::kImu) {
      const test::Truth& truth = run.truth[k++];
      if (reinitialised && truth.t > 6.0) {
        ASSERT_EQ(ekf.state(), FilterState::kRunning);
        EXPECT_LT(test::Error9(ekf.estimate().x, truth.x).head<3>().norm(), 0.15) << "t " << truth.t;
      }
    }
  }
  EXPECT_TRUE(lost);
  EXPECT_TRUE(reinitialised);
  EXPECT_EQ(ekf.counters().updates.rejected[0] >= static_cast<uint32_t>(params.health.lost_after_pose_rejections),
            true);
}

TEST(Lifecycle, LostWhenThePositionCovarianceBlowsUp) {
  test::SensorConfig cfg;
  cfg.no_pose_from = 3.0;
  cfg.no_pose_to = 100.0;
  cfg.altitude_rate = cfg.velocity_rate = 0.0;
  FilterParams params = test::MatchingParams(cfg);
  params.health.lost_position_sigma = 0.3;
  const test::Run run = test::MakeRun(10.0, cfg, 13);
  Ekf ekf(params);
  for (const test::Event& e : run.events) test::Feed(ekf, e);
  EXPECT_EQ(ekf.state(), FilterState::kLost);
  EXPECT_NE(ekf.state_reason().find("position sigma"), std::string::npos) << ekf.state_reason();
}

class BadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    run_ = test::MakeRun(2.0, cfg_, 14);
    for (const test::Event& e : run_.events) test::Feed(ekf_, e);
    ASSERT_EQ(ekf_.state(), FilterState::kRunning);
    before_ = ekf_.estimate();
  }
  void ExpectUnchanged() {
    const Estimate now = ekf_.estimate();
    EXPECT_TRUE(IsFinite(now.x) && now.P.allFinite());
    EXPECT_EQ(now.t, before_.t);
    EXPECT_EQ((now.x.p - before_.x.p).norm(), 0.0);
    EXPECT_EQ((now.P - before_.P).norm(), 0.0);
  }
  void ExpectRefused(const InputReport& r, const std::string& words) {
    EXPECT_EQ(r.result, InputResult::kRefused) << r.message;
    EXPECT_NE(r.message.find(words), std::string::npos) << r.message;
    ExpectUnchanged();
  }
  test::SensorConfig cfg_;
  test::Run run_;
  Ekf ekf_{test::MatchingParams(test::SensorConfig{})};
  Estimate before_;
};

TEST_F(BadInput, NonFiniteImuIsRefused) {
  ImuSample s{before_.t + 0.005, Eigen::Vector3d(kNan, 0, 0), Eigen::Vector3d(0, 0, 9.81)};
  ExpectRefused(ekf_.AddImu(s), "angular velocity is not finite");
  s.gyro.setZero();
  s.accel.z() = std::numeric_limits<double>::infinity();
  ExpectRefused(ekf_.AddImu(s), "linear acceleration is not finite");
  s.accel.z() = 9.81;
  s.t = kNan;
  ExpectRefused(ekf_.AddImu(s), "stamp is not finite");
}

TEST_F(BadInput, ImuTimeNotIncreasingIsRefused) {
  ImuSample s{before_.t, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 9.81)};
  ExpectRefused(ekf_.AddImu(s), "not after the previous one");
  s.t = before_.t - 0.2;
  ExpectRefused(ekf_.AddImu(s), "not after the previous one");
  EXPECT_EQ(ekf_.counters().refused, 2u);
}

TEST_F(BadInput, ImuTimeJumpingBackAndStayingRestartsTheFilter) {
  // A new timeline: back by 1.5 s, and the next sample follows the jump (a simulator reset).
  ImuSample s{before_.t - 1.5, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 9.81)};
  EXPECT_EQ(ekf_.AddImu(s).result, InputResult::kDropped);  // held: alone it may be a glitch
  ExpectUnchanged();
  s.t += 0.005;
  const InputReport r = ekf_.AddImu(s);
  EXPECT_EQ(r.result, InputResult::kReset);
  EXPECT_NE(r.message.find("time went back"), std::string::npos) << r.message;
  EXPECT_EQ(ekf_.state(), FilterState::kUninitialised);
  EXPECT_EQ(ekf_.counters().resets, 1u);
  EXPECT_EQ(ekf_.counters().updates.accepted[0], 0u);  // a new flight starts its counts afresh
}

// One IMU message stamped far off, the rest on time: it is dropped and counted, and the filter goes
// on exactly as if it had never come (0.5 s and 1.5 s ahead, 1.5 s back).
TEST_F(BadInput, ALoneImuStampGlitchIsDroppedAndTheFilterGoesOn) {
  for (const double jump : {0.5, 1.5, -1.5}) {
    Ekf clean{test::MatchingParams(test::SensorConfig{})};
    Ekf glitched{test::MatchingParams(test::SensorConfig{})};
    const test::Run run = test::MakeRun(4.0, cfg_, 14);
    size_t imu_count = 0;
    bool glitch_sent = false;
    for (const test::Event& e : run.events) {
      test::Feed(clean, e);
      test::Feed(glitched, e);
      if (e.kind == test::Event::kImu && ++imu_count == 500 && !glitch_sent) {
        ImuSample bad = e.imu;
        bad.t += jump;
        const InputReport r = glitched.AddImu(bad);
        EXPECT_EQ(r.result, InputResult::kDropped) << jump << ": " << r.message;
        glitch_sent = true;
      }
    }
    ASSERT_TRUE(glitch_sent);
    EXPECT_EQ(glitched.state(), FilterState::kRunning) << jump;
    EXPECT_EQ(glitched.counters().imu_glitches, 1u) << jump;
    EXPECT_EQ(glitched.counters().resets, 0u) << jump;
    EXPECT_EQ(glitched.counters().refused, clean.counters().refused) << jump;
    const Estimate a = clean.estimate(), b = glitched.estimate();
    EXPECT_EQ(a.t, b.t) << jump;
    EXPECT_EQ((a.x.p - b.x.p).norm(), 0.0) << jump;  // bit for bit: the glitch left no trace
    EXPECT_EQ((a.P - b.P).norm(), 0.0) << jump;
  }
}

// IMU spikes (the simulator's fault: 4 rad/s and 30 m/s^2 on one axis of one sample) are not
// integrated: with one every 100 samples the estimate stays within a centimetre of the clean run's,
// where integrating one spike alone moves the velocity by 30 m/s^2 over the sample's period.
TEST_F(BadInput, ImuSpikesAreHeldAndCounted) {
  Ekf clean{test::MatchingParams(test::SensorConfig{})};
  Ekf spiked{test::MatchingParams(test::SensorConfig{})};
  const test::Run run = test::MakeRun(4.0, cfg_, 14);
  size_t imu_count = 0;
  uint32_t sent = 0;
  for (const test::Event& e : run.events) {
    test::Feed(clean, e);
    if (e.kind == test::Event::kImu && ++imu_count % 100 == 50) {
      ImuSample bad = e.imu;
      bad.gyro[imu_count % 3] += 4.0;
      bad.accel[(imu_count + 1) % 3] += 30.0;
      EXPECT_NE(spiked.AddImu(bad).result, InputResult::kRefused);
      ++sent;
    } else {
      test::Feed(spiked, e);
    }
  }
  ASSERT_GT(sent, 5u);
  EXPECT_EQ(spiked.state(), FilterState::kRunning);
  EXPECT_EQ(spiked.counters().imu_spikes, sent);
  EXPECT_EQ(clean.counters().imu_spikes, 0u);  // the synthetic flight's own samples never trip it
  const Estimate a = clean.estimate(), b = spiked.estimate();
  EXPECT_LT((a.x.p - b.x.p).norm(), 0.01);
  EXPECT_LT((a.x.v - b.x.v).norm(), 0.01);
}

// A real step (a hard knock that stays) is taken once spike_run samples agree with each other.
TEST_F(BadInput, AStepInTheImuIsTakenAfterItsRun) {
  const Estimate start = ekf_.estimate();
  const Eigen::Vector3d level = start.x.q.conjugate() * Eigen::Vector3d(0, 0, 9.81);
  ImuSample s{start.t, Eigen::Vector3d::Zero(), level};
  const double dt = 0.005;
  const uint32_t before = ekf_.counters().imu_spikes;
  for (int k = 1; k <= 5; ++k) {
    s.t = start.t + k * dt;
    s.gyro = Eigen::Vector3d(0.0, 0.0, 10.0);  // from here on: a knock that leaves it turning at 10 rad/s
    ekf_.AddImu(s);
  }
  EXPECT_EQ(ekf_.counters().imu_spikes - before, 1u);  // the first alone was held, the second confirmed
  EXPECT_EQ(ekf_.state(), FilterState::kRunning);
}

// A real gap in the IMU (a navdata dropout): the first sample after it is held, the next confirms
// it, and the filter propagates across the gap and runs on.
TEST_F(BadInput, ARealImuGapIsPropagatedAcross) {
  const Estimate start = ekf_.estimate();
  ImuSample s{start.t + 1.0, Eigen::Vector3d::Zero(), start.x.q.conjugate() * Eigen::Vector3d(0, 0, 9.81)};
  EXPECT_EQ(ekf_.AddImu(s).result, InputResult::kDropped);
  s.t += 0.005;
  EXPECT_EQ(ekf_.AddImu(s).result, InputResult::kApplied);
  EXPECT_EQ(ekf_.state(), FilterState::kRunning);
  EXPECT_EQ(ekf_.estimate().t, s.t);
  EXPECT_EQ(ekf_.counters().imu_glitches, 0u);
  EXPECT_GT(ekf_.estimate().P(kP, kP), start.P(kP, kP));  // a second blind: less certain
}

TEST_F(BadInput, BadPosesAreRefused) {
  const NominalState x = before_.x;
  const double t = before_.t - 0.02;
  PoseMeasurement m = PoseOf(x, t);
  m.p.y() = kNan;
  ExpectRefused(ekf_.AddPose(m), "position is not finite");
  m = PoseOf(x, t);
  m.q = Eigen::Quaterniond(1.1 * m.q.coeffs());
  ExpectRefused(ekf_.AddPose(m), "norm");
  m = PoseOf(x, t);
  m.cov(2, 2) = 0.0;
  ExpectRefused(ekf_.AddPose(m), "variance 0");
  m.cov(2, 2) = -0.01;
  ExpectRefused(ekf_.AddPose(m), "<= 0");
  m = PoseOf(x, t);
  m.cov(0, 4) = 0.001;
  ExpectRefused(ekf_.AddPose(m), "not symmetric");
  m = PoseOf(x, t);
  m.cov(1, 1) = std::numeric_limits<double>::infinity();
  ExpectRefused(ekf_.AddPose(m), "covariance is not finite");
  // Positive diagonal, symmetric, indefinite: correlation 2 between x and y.
  m = PoseOf(x, t);
  m.cov(0, 1) = m.cov(1, 0) = 2.0 * std::sqrt(m.cov(0, 0) * m.cov(1, 1));
  ExpectRefused(ekf_.AddPose(m), "not positive definite");
  m = PoseOf(x, kNan);
  ExpectRefused(ekf_.AddPose(m), "stamp is not finite");
  m = PoseOf(x, t);
  m.range = -3.0;
  ExpectRefused(ekf_.AddPose(m), "pose range");
  m.range = kNan;
  ExpectRefused(ekf_.AddPose(m), "pose range");
  // Within 1e-3 of unit norm: normalised and used.
  m = PoseOf(x, t);
  m.q = Eigen::Quaterniond((1.0 + 1e-5) * m.q.coeffs());
  EXPECT_EQ(ekf_.AddPose(m).result, InputResult::kApplied);
  EXPECT_EQ(ekf_.counters().refused, 10u);
}

TEST_F(BadInput, BadAltitudeAndVelocityAreRefused) {
  const double t = before_.t - 0.02;
  ExpectRefused(ekf_.AddAltitude({t, kNan}), "range is not finite");
  ExpectRefused(ekf_.AddAltitude({t, 5.0}), "outside the valid");
  ExpectRefused(ekf_.AddAltitude({t, 0.05}), "outside the valid");
  ExpectRefused(ekf_.AddVelocity({t, Eigen::Vector3d(0, kNan, 0)}), "velocity is not finite");
}

TEST(Parameters, InvalidValuesAreRefusedByName) {
  FilterParams p;
  p.gravity = -9.81;
  p.altitude.max_range = 0.1;
  p.pose.position_sigma_correlated = -0.06;
  p.pose.correlation_time = 0.0;
  const std::string error = Validate(p);
  EXPECT_NE(error.find("gravity"), std::string::npos) << error;
  EXPECT_NE(error.find("altitude_max_range"), std::string::npos) << error;
  EXPECT_NE(error.find("pose_position_sigma_correlated"), std::string::npos) << error;
  EXPECT_NE(error.find("pose_correlation_time"), std::string::npos) << error;
  EXPECT_THROW(Ekf{p}, std::invalid_argument);
  EXPECT_TRUE(Validate(FilterParams{}).empty()) << Validate(FilterParams{});
}

TEST(Parameters, DisabledInputsAreDroppedAndMaskedAxesIgnored) {
  test::SensorConfig cfg;
  FilterParams params = test::MatchingParams(cfg);
  params.altitude.enabled = false;
  params.pose.mask = {true, true, true, false, false, false};  // position only
  const test::Run run = test::MakeRun(3.0, cfg, 15);
  Ekf ekf(params);
  for (const test::Event& e : run.events) test::Feed(ekf, e);
  ASSERT_EQ(ekf.state(), FilterState::kRunning);
  EXPECT_EQ(ekf.AddAltitude({ekf.estimate().t - 0.01, 1.0}).result, InputResult::kDropped);
  // A pose 30 deg off in attitude but right in position passes a position-only gate (3 DoF).
  const test::Truth truth = test::TrajectoryAt(ekf.estimate().t - 0.01);
  PoseMeasurement m = PoseOf(truth.x, truth.t);
  m.q = (ExpQ(Eigen::Vector3d(0.0, 0.0, 30.0 * M_PI / 180.0)) * m.q).normalized();
  const InputReport r = ekf.AddPose(m);
  EXPECT_EQ(r.result, InputResult::kApplied);
  EXPECT_TRUE(r.accepted);
  EXPECT_EQ(ekf.counters().updates.last[0].dof, 3);
}

}  // namespace
}  // namespace imav::ekf
