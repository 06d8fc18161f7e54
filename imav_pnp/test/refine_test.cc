// The refinement's analytic Jacobian against finite differences, and its convergence.
#include "imav_pnp/refine.h"

#include <gtest/gtest.h>

#include "imav_common/so3.h"
#include "imav_pnp/synthetic.h"

namespace imav::pnp {
namespace {

PreparedProblem Prepared(const SyntheticCase& c) {
  PreparedProblem p;
  EXPECT_EQ(Prepare(c.problem, 1e-6, &p), "");
  return p;
}

Pose Perturbed(const Pose& pose, const Eigen::Matrix<double, 6, 1>& d) {
  return {Exp(d.head<3>()) * pose.R, pose.t + d.tail<3>()};
}

TEST(Refine, GradientAndHessianMatchFiniteDifferencesWithDistortionAndPrior) {
  std::mt19937_64 rng(11);
  SyntheticCase c = PlanarTargetCase(6, 2.0, 5.0, Eigen::Vector3d(100, 20, 3), 1.0, rng);
  c.problem.dist = {-0.3, 0.1, 0.002, -0.001, 0.01};
  MakeImagePoints(&c, 1.0, rng);
  c.problem.sigma_px = {0.5, 1.0, 2.0, 1.0, 0.7, 1.5};
  PosePrior prior;
  prior.R = Exp(Eigen::Vector3d(0.02, -0.01, 0.03)) * c.R;
  prior.t = c.t + Eigen::Vector3d(0.1, -0.2, 0.05);
  prior.has_translation = true;
  prior.covariance = Matrix6d::Identity() * 0.01;
  c.problem.prior = prior;
  const PreparedProblem p = Prepared(c);
  const Pose local = Perturbed(p.ToLocal({c.R, c.t}), (Eigen::Matrix<double, 6, 1>() << 0.01, -0.02, 0.01, 0.05, 0.02, -0.1).finished());

  Matrix6d H;
  Eigen::Matrix<double, 6, 1> g;
  double cost = 0.0;
  ASSERT_TRUE(NormalEquations(p, local, 1e-3, true, &H, &g, &cost));
  EXPECT_NEAR(cost, PoseCost(p, local, 1e-3), 1e-9 * cost);
  const double h = 1e-6;
  Eigen::Matrix<double, 6, 1> numeric_g;
  for (int i = 0; i < 6; ++i) {
    const Eigen::Matrix<double, 6, 1> d = h * Eigen::Matrix<double, 6, 1>::Unit(i);
    numeric_g(i) = (PoseCost(p, Perturbed(local, d), 1e-3) - PoseCost(p, Perturbed(local, -d), 1e-3)) / (4 * h);
  }
  EXPECT_LT((numeric_g - g).norm(), 1e-5 * (1.0 + g.norm())) << numeric_g.transpose() << "\n" << g.transpose();
  // The Gauss-Newton H is the Hessian up to residual-weighted second derivatives: check it on
  // the noise-free problem at the truth, where those vanish.
  SyntheticCase exact = c;
  MakeImagePoints(&exact, 0.0, rng);
  exact.problem.prior.reset();
  const PreparedProblem q = Prepared(exact);
  const Pose truth = q.ToLocal({c.R, c.t});
  ASSERT_TRUE(NormalEquations(q, truth, 1e-3, true, &H, &g, &cost));
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) {
      const Eigen::Matrix<double, 6, 1> di = 1e-4 * Eigen::Matrix<double, 6, 1>::Unit(i);
      const Eigen::Matrix<double, 6, 1> dj = 1e-4 * Eigen::Matrix<double, 6, 1>::Unit(j);
      const double numeric = (PoseCost(q, Perturbed(truth, di + dj), 0) - PoseCost(q, Perturbed(truth, di - dj), 0) -
                              PoseCost(q, Perturbed(truth, dj - di), 0) + PoseCost(q, Perturbed(truth, -di - dj), 0)) /
                             (4 * 1e-8) / 2.0;
      EXPECT_NEAR(numeric, H(i, j), 1e-3 * (1.0 + std::abs(H(i, j)))) << i << "," << j;
    }
  }
}

TEST(Refine, ConvergesToTheTruthOnNoiseFreeData) {
  std::mt19937_64 rng(12);
  for (int k = 0; k < 20; ++k) {
    const SyntheticCase c = PlanarTargetCase(4 + k % 5, 2.0, 8.0, Eigen::Vector3d(300, -200, 0), 0.0, rng);
    const PreparedProblem p = Prepared(c);
    Eigen::Matrix<double, 6, 1> d;
    d << 0.03, -0.02, 0.02, 0.2, -0.1, 0.3;
    const RefineResult r = RefinePose(p, Perturbed(p.ToLocal({c.R, c.t}), d), 50, 1e-3);
    ASSERT_TRUE(r.converged);
    const Pose object = p.ToObject(r.pose);
    EXPECT_LT(RotationAngle(object.R, c.R), 1e-9);
    EXPECT_LT(((-object.R.transpose() * object.t) - (-c.R.transpose() * c.t)).norm(), 1e-8);
  }
}

}  // namespace
}  // namespace imav::pnp
