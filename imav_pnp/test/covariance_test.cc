// The refined method's covariance against Monte Carlo: on the arena's façade (8 corners, 7 m,
// sigma 1 px) the mean NEES e^T Cov^-1 e of N runs, e = (Log(R R_true^T), t - t_true), must lie
// in its 95 % band: N * mean ~ chi2(6N) when the covariance is right. With sigma estimated from
// the residuals NEES is 6 F(6, 2n-6), mean 6 nu / (nu - 2).
// 7 m, not 10 m: the first-order covariance is a linearisation, and with these 8 corners it is
// measurably optimistic from about 10 m on (mean NEES 6.6 at 10 m, 9.7 at 14 m; pnp_accuracy
// reports it), as pnp.md and the issue warn.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include "imav_common/config_paths.h"
#include "imav_common/so3.h"
#include "imav_pnp/covariance.h"
#include "imav_pnp/synthetic.h"

namespace imav::pnp {
namespace {

double Nees(const PnpResult& r, const SyntheticCase& c) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = Log(r.R * c.R.transpose());
  e.tail<3>() = r.t - c.t;
  return e.dot(r.covariance.ldlt().solve(e));
}

class FacadeCovariance : public ::testing::Test {
 protected:
  void SetUp() override {
    arena_ = LoadArena(DefaultArenaPath());
    camera_ = LoadCameraInfoYaml(DefaultCameraInfoPath());
  }
  Arena arena_;
  CameraModel camera_;
};

TEST_F(FacadeCovariance, NeesOfRefinedWithKnownSigmaIsInsideTheBand) {
  std::mt19937_64 rng(31);
  const int runs = 1000;
  double sum = 0.0;
  for (int k = 0; k < runs; ++k) {
    SyntheticCase c = FacadeCase(arena_, camera_, 8, 7.0, 1.0, rng);  // with the lens distortion
    c.problem.sigma_px.assign(8, 1.0);
    const PnpResult r = SolvePnp(Method::kRefined, c.problem);
    ASSERT_TRUE(r.ok) << r.status;
    EXPECT_FALSE(r.sigma_estimated);
    sum += Nees(r, c);
  }
  const double mean = sum / runs;
  // chi2(6000) 95 % interval, normal approximation: 6000 +- 1.96 sqrt(12000).
  const double half_band = 1.96 * std::sqrt(12.0 * runs) / runs;
  EXPECT_NEAR(mean, 6.0, half_band);
}

TEST_F(FacadeCovariance, NeesWithEstimatedSigmaFollowsTheFDistribution) {
  std::mt19937_64 rng(32);
  const int runs = 1000;
  const double nu = 2 * 8 - 6;
  double sum = 0.0;
  for (int k = 0; k < runs; ++k) {
    const SyntheticCase c = FacadeCase(arena_, camera_, 8, 7.0, 1.0, rng);
    const PnpResult r = SolvePnp(Method::kRefined, c.problem);
    ASSERT_TRUE(r.ok) << r.status;
    EXPECT_TRUE(r.sigma_estimated);
    sum += Nees(r, c);
  }
  // 6 F(6, nu): mean 6 nu / (nu - 2), variance 36 * 2 nu^2 (nu + 4) / (6 (nu - 2)^2 (nu - 4)).
  const double expected = 6.0 * nu / (nu - 2.0);
  const double var = 36.0 * 2.0 * nu * nu * (6.0 + nu - 2.0) / (6.0 * (nu - 2.0) * (nu - 2.0) * (nu - 4.0));
  EXPECT_NEAR(sum / runs, expected, 1.96 * std::sqrt(var / runs));
}

TEST_F(FacadeCovariance, AtTheTruthTheCovarianceIsTheCramerRaoBound) {
  std::mt19937_64 rng(33);
  SyntheticCase c = FacadeCase(arena_, camera_, 8, 10.0, 0.0, rng);
  c.problem.sigma_px.assign(8, 0.7);
  const PnpResult r = SolvePnp(Method::kRefined, c.problem);
  ASSERT_TRUE(r.ok);
  const Matrix6d bound = CramerRaoBound(c.problem.K, c.problem.dist, c.problem.object_points, c.R, c.t, 0.7);
  EXPECT_LT((r.covariance - bound).norm(), 1e-6 * bound.norm());
  // The camera centre: the formula of docs/background/pnp.md.
  const Eigen::Matrix3d cov_C = CameraCentreCovariance(c.R, c.t, bound);
  EXPECT_GT(cov_C.trace(), 0.0);
  EXPECT_LT(std::sqrt(cov_C.trace()), 1.0);  // well under a metre at 10 m with 0.7 px
}

TEST_F(FacadeCovariance, APriorShrinksTheCovarianceAndPicksThePlanarSolution) {
  std::mt19937_64 rng(34);
  int wrong_without = 0, wrong_with = 0;
  for (int k = 0; k < 200; ++k) {
    // Four coplanar points from far away: the two-fold ambiguity bites.
    SyntheticCase c = FacadeCase(arena_, camera_, 4, 12.0, 2.0, rng);
    c.problem.sigma_px.assign(4, 2.0);
    const PnpResult plain = SolvePnp(Method::kRefined, c.problem);
    PosePrior prior;  // an IMU-grade attitude: 2 deg
    prior.R = Exp(Eigen::Vector3d(0.01, -0.02, 0.015)) * c.R;
    prior.covariance.topLeftCorner<3, 3>() = Eigen::Matrix3d::Identity() * std::pow(2.0 * M_PI / 180.0, 2);
    c.problem.prior = prior;
    const PnpResult with = SolvePnp(Method::kRefined, c.problem);
    ASSERT_TRUE(with.ok) << with.status;
    if (plain.ok && RotationAngle(plain.R, c.R) > 10.0 * M_PI / 180.0) ++wrong_without;
    if (RotationAngle(with.R, c.R) > 10.0 * M_PI / 180.0) ++wrong_with;
    if (plain.ok && RotationAngle(plain.R, c.R) < 10.0 * M_PI / 180.0) {
      const double with_trace = with.covariance.block(0, 0, 3, 3).trace();
      EXPECT_LT(with_trace, plain.covariance.block(0, 0, 3, 3).trace());
    }
  }
  EXPECT_EQ(wrong_with, 0);
  EXPECT_GE(wrong_without, wrong_with);
}

}  // namespace
}  // namespace imav::pnp
