// Statistical consistency on synthetic flights: the filter's errors must match its covariance.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>

#include "imav_ekf/filter.h"
#include "synthetic.h"

namespace imav::ekf {
namespace {

constexpr double kSettle = 2.0;  // s after the start before statistics count (initial transient)
constexpr int kRuns = 50;
constexpr double kDuration = 8.0;

using Vec9 = Eigen::Matrix<double, 9, 1>;

// Errors within 3 sigma of the filter's own variances at least 95 % of the time, per block
// (position, velocity, attitude), over 50 seeded runs; and the Monte Carlo mean NEES (9 DoF:
// p, v, theta) and NIS (pose 6, altitude 1, velocity 3 DoF) inside their 95 % chi-square bands.
// For N runs of a consistent filter, N * mean NEES ~ chi2(N n): the band is
// [chi2_0.025(N n) / N, chi2_0.975(N n) / N]. The per-instant means must fall in the band at least
// 90 % of the time (95 % expected; neighbouring instants are correlated), and their time average
// must lie in the band too.
TEST(Consistency, MonteCarloErrorsNeesAndNis) {
  const test::SensorConfig cfg;
  const FilterParams params = test::MatchingParams(cfg);
  const int samples = static_cast<int>((kDuration - kSettle) * 10);  // 10 Hz evaluation
  std::vector<double> nees_sum(samples, 0.0);
  std::array<int, 3> inside{}, total{};
  std::map<int, std::array<double, 3>> nis_sum;   // by measurement stamp (ms): pose, altitude, velocity
  std::map<int, std::array<int, 3>> nis_count;
  for (int run_index = 0; run_index < kRuns; ++run_index) {
    const test::Run run = test::MakeRun(kDuration, cfg, 1000 + run_index);
    Ekf ekf(params);
    std::array<double, 3> seen_stamp{-1.0, -1.0, -1.0};
    test::Drive(ekf, run, [&](const test::Truth& truth, const Ekf& f) {
      const double since_start = truth.t - run.truth.front().t;
      if (since_start >= kSettle) {
        ASSERT_EQ(f.state(), FilterState::kRunning) << "run " << run_index;
      }
      const FilterCounters c = f.counters();
      for (int i = 0; i < 3; ++i) {  // record each measurement's NIS once, from its latest replay
        if (c.updates.last_stamp[i] > seen_stamp[i] && c.updates.last[i].used) {
          seen_stamp[i] = c.updates.last_stamp[i];
          const int key = static_cast<int>(std::lround(seen_stamp[i] * 1000));
          nis_sum[key][i] += c.updates.last[i].nis;
          ++nis_count[key][i];
        }
      }
      if (since_start < kSettle) return;
      const Estimate e = f.estimate();
      const Vec9 err = test::Error9(e.x, truth.x);
      const Eigen::Matrix<double, 9, 9> P9 = e.P.topLeftCorner<9, 9>();
      for (int i = 0; i < 9; ++i) {
        inside[i / 3] += std::abs(err(i)) <= 3.0 * std::sqrt(P9(i, i));
        ++total[i / 3];
      }
      const int slot = static_cast<int>(std::lround((since_start - kSettle) * 200));
      if (slot % 20 == 0 && slot / 20 < samples) nees_sum[slot / 20] += err.dot(P9.ldlt().solve(err));
    });
  }
  const char* names[] = {"position", "velocity", "attitude"};
  for (int b = 0; b < 3; ++b) {
    const double fraction = static_cast<double>(inside[b]) / total[b];
    EXPECT_GE(fraction, 0.95) << names[b] << " within 3 sigma";
    std::printf("%s within 3 sigma: %.4f\n", names[b], fraction);
  }

  const double lo = test::ChiSquareQuantile(0.025, kRuns * 9) / kRuns;
  const double hi = test::ChiSquareQuantile(0.975, kRuns * 9) / kRuns;
  int in_band = 0;
  double average = 0.0;
  for (double s : nees_sum) {
    const double mean = s / kRuns;
    in_band += mean >= lo && mean <= hi;
    average += mean / samples;
  }
  std::printf("NEES: band [%.3f, %.3f], time-averaged mean %.3f, %d of %d instants in band\n", lo, hi, average,
              in_band, samples);
  EXPECT_GE(in_band, 0.9 * samples);
  EXPECT_GE(average, lo);
  EXPECT_LE(average, hi);

  const int dofs[] = {6, 1, 3};
  const char* inputs[] = {"pose", "altitude", "velocity"};
  for (int i = 0; i < 3; ++i) {
    int instants = 0, ok = 0;
    double avg = 0.0;
    for (const auto& [stamp, sums] : nis_sum) {
      const int n = nis_count[stamp][i];
      if (n < kRuns * 9 / 10 || stamp < 1000 * (1.0 + kSettle)) continue;  // every run saw it, after settling
      const double mean = sums[i] / n;
      const double nlo = test::ChiSquareQuantile(0.025, n * dofs[i]) / n;
      const double nhi = test::ChiSquareQuantile(0.975, n * dofs[i]) / n;
      ok += mean >= nlo && mean <= nhi;
      avg += mean;
      ++instants;
    }
    ASSERT_GT(instants, 0) << inputs[i];
    avg /= instants;
    std::printf("%s NIS: time-averaged mean %.3f (dof %d), %d of %d instants in band\n", inputs[i], avg, dofs[i], ok,
                instants);
    EXPECT_GE(ok, 0.9 * instants) << inputs[i];
    EXPECT_NEAR(avg, dofs[i], 0.15 * dofs[i]) << inputs[i];
  }
}

// Units whose true IMU noise is half or twice the filter's assumption: the filter may be
// conservative (a NEES below its band) but never overconfident (above it), and its errors stay
// within 3 sigma at least 95 % of the time. 30 runs each.
TEST(Consistency, NeverOverconfidentOnNoisierOrQuieterUnits) {
  constexpr int kScaledRuns = 30;
  for (const double scale : {0.5, 2.0}) {
    test::SensorConfig cfg;
    cfg.imu_noise_scale = scale;
    const FilterParams params = test::MatchingParams(test::SensorConfig{});  // told the nominal unit
    double nees = 0.0, scale_sum = 0.0;
    int count = 0, inside = 0, total = 0;
    for (int run_index = 0; run_index < kScaledRuns; ++run_index) {
      const test::Run run = test::MakeRun(kDuration, cfg, 3000 + run_index);
      Ekf ekf(params);
      test::Drive(ekf, run, [&](const test::Truth& truth, const Ekf& f) {
        const double since_start = truth.t - run.truth.front().t;
        const int slot = static_cast<int>(std::lround(since_start * 200));
        if (since_start < kSettle || slot % 20 != 0) return;
        ASSERT_EQ(f.state(), FilterState::kRunning);
        const Estimate e = f.estimate();
        const Vec9 err = test::Error9(e.x, truth.x);
        const Eigen::Matrix<double, 9, 9> P9 = e.P.topLeftCorner<9, 9>();
        nees += err.dot(P9.ldlt().solve(err));
        scale_sum += e.accel_noise_scale;
        ++count;
        for (int i = 0; i < 9; ++i) {
          inside += std::abs(err(i)) <= 3.0 * std::sqrt(P9(i, i));
          ++total;
        }
      });
    }
    // The mean of `count` NEES values of 9 DoF; its band as for kScaledRuns independent runs (the
    // instants of one run are correlated, so the run count, not the sample count, sets the width).
    const double mean = nees / count;
    const double hi = test::ChiSquareQuantile(0.975, kScaledRuns * 9) / kScaledRuns;
    std::printf("IMU noise x%.1f: mean NEES %.3f (upper 95 %% bound %.3f), %.4f within 3 sigma, accelerometer variance scale %.2f\n",
                scale, mean, hi, static_cast<double>(inside) / total, scale_sum / count);
    EXPECT_LE(mean, hi) << "overconfident with the IMU noise x" << scale;
    EXPECT_GE(static_cast<double>(inside) / total, 0.95) << scale;
  }
}

// Biases are observable from the pose (gyro through the attitude, accelerometer through the
// position under rotation): after 30 s each estimate lies within 3 sigma of the true (drifting)
// bias, and its sigma has shrunk to under a third of the initial one.
TEST(Consistency, BiasesConvergeToTheTruth) {
  test::SensorConfig cfg;
  cfg.gyro_bias0 = Eigen::Vector3d(0.008, -0.006, 0.005);
  cfg.accel_bias0 = Eigen::Vector3d(0.12, -0.09, 0.1);
  const FilterParams params = test::MatchingParams(cfg);
  const test::Run run = test::MakeRun(30.0, cfg, 7);
  Ekf ekf(params);
  test::Drive(ekf, run, [](const test::Truth&, const Ekf&) {});
  ASSERT_EQ(ekf.state(), FilterState::kRunning);
  const Estimate e = ekf.estimate();
  const test::Truth& truth = run.truth.back();
  for (int i = 0; i < 3; ++i) {
    const double sg = std::sqrt(e.P(kBg + i, kBg + i)), sa = std::sqrt(e.P(kBa + i, kBa + i));
    EXPECT_LE(std::abs(e.x.bg(i) - truth.x.bg(i)), 3.0 * sg) << "gyro bias axis " << i;
    EXPECT_LE(std::abs(e.x.ba(i) - truth.x.ba(i)), 3.0 * sa) << "accel bias axis " << i;
    EXPECT_LT(sg, params.init.gyro_bias_sigma / 3.0) << i;
    EXPECT_LT(sa, params.init.accel_bias_sigma / 3.0) << i;
    std::printf("axis %d: gyro bias %.5f (true %.5f, sigma %.5f), accel bias %.4f (true %.4f, sigma %.4f)\n", i,
                e.x.bg(i), truth.x.bg(i), sg, e.x.ba(i), truth.x.ba(i), sa);
  }
}

// Dead-reckoning on a biased on-board velocity: poses for 14 s, then none for 6 s (as from the
// window to the landing inside). With the bias a state, the horizontal position error at the end
// lies within 3 sigma (and the bias within 3 sigma of the truth when the poses stop) in at least
// 90 % of the axis-runs; a filter told the velocity is unbiased has the same error but a sigma
// too small for it in most of them.
TEST(Consistency, BiasedVelocityDeadReckoningStaysWithinItsSigma) {
  test::SensorConfig cfg;
  cfg.velocity_bias0 = Eigen::Vector3d(0.08, -0.06, 0.03);
  cfg.velocity_bias_random_walk = 0.005;
  cfg.velocity_bias_sigma = 0.1;
  cfg.no_pose_from = 15.0;  // stamps start at 1 s
  cfg.no_pose_to = 1e9;
  FilterParams unbiased = test::MatchingParams(cfg);
  unbiased.velocity.bias_random_walk = 0.0;
  unbiased.velocity.bias_sigma = 0.0;
  constexpr int kBiasRuns = 20;
  int bias_inside = 0, end_inside = 0, unbiased_end_inside = 0;
  for (int run_index = 0; run_index < kBiasRuns; ++run_index) {
    const test::Run run = test::MakeRun(20.0, cfg, 2000 + run_index);
    Ekf ekf(test::MatchingParams(cfg)), naive(unbiased);
    test::Drive(ekf, run, [&](const test::Truth& truth, const Ekf& f) {
      if (std::abs(truth.t - cfg.no_pose_from) > 1e-9) return;
      const Estimate e = f.estimate();
      for (int i = 0; i < 3; ++i) {
        bias_inside += std::abs(e.x.bv(i) - truth.x.bv(i)) <= 3.0 * std::sqrt(e.P(kBv + i, kBv + i));
      }
    });
    test::Drive(naive, run, [](const test::Truth&, const Ekf&) {});
    ASSERT_EQ(ekf.state(), FilterState::kRunning);
    ASSERT_EQ(naive.state(), FilterState::kRunning);
    const test::Truth& truth = run.truth.back();
    for (const Ekf* f : {&ekf, &naive}) {
      const Estimate e = f->estimate();
      int inside = 0;
      for (int i = 0; i < 2; ++i) inside += std::abs(e.x.p(i) - truth.x.p(i)) <= 3.0 * std::sqrt(e.P(kP + i, kP + i));
      (f == &ekf ? end_inside : unbiased_end_inside) += inside;
    }
  }
  std::printf("velocity bias within 3 sigma at the last pose: %d of %d; position within 3 sigma after 6 s "
              "without poses: %d of %d (%d of %d without the bias state)\n",
              bias_inside, 3 * kBiasRuns, end_inside, 2 * kBiasRuns, unbiased_end_inside, 2 * kBiasRuns);
  EXPECT_GE(bias_inside, 0.9 * 3 * kBiasRuns);
  EXPECT_GE(end_inside, 0.9 * 2 * kBiasRuns);
  EXPECT_LT(unbiased_end_inside, 0.5 * 2 * kBiasRuns);
}

// Poses sharing a calibration's error from frame to frame (a Gauss-Markov offset of 6 cm and 1 s,
// three times their white noise): fused as independent, 30 poses a second average it away and the
// filter believes its position to about 1 cm, overconfident; with the correlated term told, the
// position NEES (3 DoF) averaged over the runs and the time after settling lies inside or below the
// 95 % band of the runs' mean, and not far below it (the equivalent white noise is conservative for
// spans near the correlation time, by at most a factor 2: not below half of the DoF).
TEST(Consistency, CorrelatedPoseErrorIsNotAveragedAway) {
  test::SensorConfig cfg;
  cfg.pose_position_sigma = 0.02;
  cfg.pose_position_correlated_sigma = 0.06;
  cfg.pose_correlation_time = 1.0;
  const FilterParams told = test::MatchingParams(cfg);
  FilterParams naive = told;
  naive.pose.position_sigma_correlated = 0.0;
  constexpr int kCorrelatedRuns = 30;
  constexpr double kSpan = 10.0;
  double told_sum = 0.0, naive_sum = 0.0;
  int count = 0, naive_count = 0, naive_lost = 0;
  for (int run_index = 0; run_index < kCorrelatedRuns; ++run_index) {
    const test::Run run = test::MakeRun(kSpan, cfg, 3000 + run_index);
    const FilterParams* both[] = {&told, &naive};
    for (const FilterParams* params : both) {
      Ekf ekf(*params);
      int slot = 0;
      test::Drive(ekf, run, [&](const test::Truth& truth, const Ekf& f) {
        if (truth.t - run.truth.front().t < kSettle || slot++ % 20 != 0) return;  // 10 Hz after settling
        if (f.state() != FilterState::kRunning) {
          if (params == &told) ADD_FAILURE() << "run " << run_index << ": " << f.state_reason();
          naive_lost += params == &naive;
          return;
        }
        const Estimate e = f.estimate();
        const Eigen::Vector3d err = e.x.p - truth.x.p;
        const double nees = err.dot(e.P.block<3, 3>(kP, kP).ldlt().solve(err));
        (params == &told ? told_sum : naive_sum) += nees;
        (params == &told ? count : naive_count) += 1;
      });
    }
  }
  ASSERT_GT(count, 0);
  const double told_mean = told_sum / count, naive_mean = naive_count ? naive_sum / naive_count : 0.0;
  // The band of the mean of kCorrelatedRuns independent values (instants of one run are not).
  const double hi = test::ChiSquareQuantile(0.975, kCorrelatedRuns * 3) / kCorrelatedRuns;
  std::printf("correlated pose error: position NEES %.3f told, %.3f fused as white (upper 95 %% bound %.3f); "
              "fused as white, %d of %d instants lost\n", told_mean, naive_mean, hi, naive_lost, naive_lost + naive_count);
  EXPECT_LE(told_mean, hi);
  EXPECT_GE(told_mean, 1.5);
  EXPECT_GT(naive_mean, hi);  // overconfident where it still runs
}

// The offset's sigma follows the range (a calibration's angle moves the pose in proportion to it):
// flown on poses seen from 8 m and from 3 m, the horizontal offset's variance stays at most its
// stationary (0.012 m per metre of range)^2 and well above zero (6 s of a 1 s Gauss-Markov process
// give a few independent looks at it: a quarter of it is a loose floor), while the sonar, which
// measures height alone, takes most of the vertical one. The horizontal position sigma, which the
// offset dominates, scales with the range: between the pure ratio 8/3 and 3/4 of it (the poses'
// white part does not scale). Height does not scale.
TEST(Consistency, OffsetSigmaFollowsThePosesRange) {
  std::map<double, Eigen::Vector3d> sigma;
  for (const double range : {8.0, 3.0}) {
    test::SensorConfig cfg;
    cfg.pose_position_sigma = 0.02;
    cfg.pose_range = range;
    FilterParams params = test::MatchingParams(cfg);
    params.pose.position_sigma_correlated = 0.02;
    params.pose.position_sigma_correlated_per_m = 0.012;
    Ekf ekf(params);
    const test::Run run = test::MakeRun(6.0, cfg, 4000);
    test::Drive(ekf, run, [](const test::Truth&, const Ekf&) {});
    ASSERT_EQ(ekf.state(), FilterState::kRunning);
    const Estimate e = ekf.estimate();
    const double stationary = 0.012 * range * 0.012 * range;
    for (int i = 0; i < 3; ++i) sigma[range](i) = std::sqrt(e.P(kP + i, kP + i));
    for (int i = 0; i < 2; ++i) {
      EXPECT_LE(e.P(kOp + i, kOp + i), stationary * (1.0 + 1e-9)) << "range " << range << " axis " << i;
      EXPECT_GE(e.P(kOp + i, kOp + i), 0.25 * stationary) << "range " << range << " axis " << i;
    }
    EXPECT_LT(e.P(kOp + 2, kOp + 2), 0.5 * stationary) << "range " << range;
  }
  std::printf("position sigma from 8 m: %.4f %.4f %.4f m; from 3 m: %.4f %.4f %.4f m\n", sigma[8.0](0),
              sigma[8.0](1), sigma[8.0](2), sigma[3.0](0), sigma[3.0](1), sigma[3.0](2));
  for (int i = 0; i < 2; ++i) {
    EXPECT_LE(sigma[8.0](i) / sigma[3.0](i), 8.0 / 3.0) << "axis " << i;
    EXPECT_GE(sigma[8.0](i) / sigma[3.0](i), 0.75 * 8.0 / 3.0) << "axis " << i;
  }
  EXPECT_NEAR(sigma[8.0](2), sigma[3.0](2), 0.2 * sigma[3.0](2));
}

}  // namespace
}  // namespace imav::ekf
