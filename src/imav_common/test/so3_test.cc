// SO(3) for both users: the PnP refinement (matrices, left perturbations) and the EKF (quaternions,
// right perturbations). Angles run from 0 through the series thresholds to just below pi.
#include "imav_common/so3.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <vector>

namespace imav {
namespace {

constexpr double kEps = 2.220446049250313e-16;

// Exactly 0, the series branches (Exp below 1e-8, the Jacobians below 1e-6), either side of
// them, the middle, and just below pi.
const std::vector<double> kAngles = {0.0, 1e-12, 1e-9, 3e-7, 2e-6, 1e-3, 0.3, 1.0, 2.0, 3.0,
                                     M_PI - 1e-3, M_PI - 1e-6, M_PI - 1e-9};

std::vector<Eigen::Vector3d> RotationVectors(uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<Eigen::Vector3d> out;
  for (double angle : kAngles) {
    for (int k = 0; k < 10; ++k) out.push_back(angle * Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized());
  }
  return out;
}

Eigen::Matrix3d Reference(const Eigen::Vector3d& w) {
  return w.norm() == 0.0 ? Eigen::Matrix3d::Identity()
                         : Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
}

TEST(So3, HatIsTheCrossProductAndVeeItsInverse) {
  const Eigen::Vector3d a(0.3, -1.2, 2.0), b(-0.7, 0.4, 1.1);
  EXPECT_LT((Hat(a) * b - a.cross(b)).norm(), 4 * kEps);  // one rounding per product and sum
  EXPECT_EQ(Vee(Hat(a)), a);
  EXPECT_EQ(Hat(a).transpose(), -Hat(a));
}

TEST(So3, ExpAndExpQAgreeWithAngleAxis) {
  // Entries of size <= 1, each a few roundings from the exact value: 1e-15 is ~5 eps.
  for (const Eigen::Vector3d& w : RotationVectors(1)) {
    const Eigen::Matrix3d R = Exp(w);
    const Eigen::Quaterniond q = ExpQ(w);
    EXPECT_LT((R - Reference(w)).cwiseAbs().maxCoeff(), 1e-15) << w.transpose();
    EXPECT_LT((q.toRotationMatrix() - Reference(w)).cwiseAbs().maxCoeff(), 1e-15) << w.transpose();
    EXPECT_NEAR(q.norm(), 1.0, 2 * kEps);
    EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-15);
  }
}

TEST(So3, LogInvertsExpUpToPi) {
  // The angle comes from atan2(|v|, w) of the quaternion, whose parts are exact to a few eps even
  // near pi (Eigen's matrix-to-quaternion takes the largest diagonal there), so the vector is exact
  // to a few eps times its length: 1e-14 for |w| <= pi.
  for (const Eigen::Vector3d& w : RotationVectors(2)) {
    EXPECT_LT((Log(Exp(w)) - w).norm(), 1e-14) << w.transpose();
    EXPECT_LT((LogQ(ExpQ(w)) - w).norm(), 1e-14) << w.transpose();
  }
}

TEST(So3, LogTakesTheShortWayForEitherSignOfQ) {
  for (const Eigen::Vector3d& w : RotationVectors(3)) {
    const Eigen::Quaterniond q = ExpQ(w);
    EXPECT_EQ(LogQ(q), LogQ(Eigen::Quaterniond(-q.coeffs()))) << w.transpose();
  }
  // Past pi the short way is the other way round: angle 2 pi - a about -axis.
  const Eigen::Vector3d axis = Eigen::Vector3d(1.0, -2.0, 0.5).normalized();
  EXPECT_LT((Log(Exp((M_PI + 0.5) * axis)) - (-(M_PI - 0.5) * axis)).norm(), 1e-14);
}

// Central differences of f at w along the tangent directions, with step h.
Eigen::Matrix3d Numeric(const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& f, double h) {
  Eigen::Matrix3d J;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d d = h * Eigen::Vector3d::Unit(i);
    J.col(i) = (f(d) - f(-d)) / (2.0 * h);
  }
  return J;
}

TEST(So3, JacobiansMatchFiniteDifferencesFromZeroToNearPi) {
  // Step 1e-6: the truncation error is ~h^2 |f'''| ~ 1e-12, the rounding error ~eps |Log| / h
  // <= 1e-9. Just below pi the step must not cross the cut of Log: only angles up to pi - 1e-3.
  const double h = 1e-6;
  for (const Eigen::Vector3d& w : RotationVectors(4)) {
    if (w.norm() > M_PI - 1e-4) continue;
    const Eigen::Matrix3d R = Exp(w);
    const Eigen::Quaterniond q = ExpQ(w);
    const Eigen::Matrix3d left = Numeric([&](const Eigen::Vector3d& d) { return Log(Exp(d) * R); }, h);
    const Eigen::Matrix3d right = Numeric([&](const Eigen::Vector3d& d) { return LogQ(q * ExpQ(d)); }, h);
    EXPECT_LT((left - LeftJacobianInverse(w)).cwiseAbs().maxCoeff(), 2e-9) << w.transpose();
    EXPECT_LT((right - RightJacobianInverse(w)).cwiseAbs().maxCoeff(), 2e-9) << w.transpose();
  }
}

TEST(So3, JacobiansAreContinuousAcrossTheSeriesThreshold) {
  // Either side of a = 1e-6 the series and the closed form differ by the series' next term,
  // O(a^2 |W|^2) ~ 1e-24, and by the closed form's cancellation in c(a): ~eps / a^2 * a^2 = eps.
  const Eigen::Vector3d axis = Eigen::Vector3d(0.2, 0.9, -0.4).normalized();
  const Eigen::Matrix3d below = RightJacobianInverse((1e-6 * (1.0 - 1e-9)) * axis);
  const Eigen::Matrix3d above = RightJacobianInverse((1e-6 * (1.0 + 1e-9)) * axis);
  EXPECT_LT((below - above).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_EQ(LeftJacobianInverse(axis), RightJacobianInverse(-axis));
}

TEST(So3, JacobiansAreFiniteAtPi) {
  // c(pi) = 1 / pi^2: Jr^-1(w) = I + W/2 + W^2 / pi^2 at |w| = pi.
  const Eigen::Vector3d w = M_PI * Eigen::Vector3d(0.6, 0.0, 0.8);
  const Eigen::Matrix3d W = Hat(w);
  const Eigen::Matrix3d expected = Eigen::Matrix3d::Identity() + 0.5 * W + W * W / (M_PI * M_PI);
  EXPECT_LT((RightJacobianInverse(w) - expected).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(So3, NearestRotationAndRotationAngle) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  for (const Eigen::Vector3d& w : RotationVectors(6)) {
    const Eigen::Matrix3d R = Exp(w);
    Eigen::Matrix3d noisy = R;
    for (int i = 0; i < 9; ++i) noisy(i) += 1e-6 * n(rng);
    const Eigen::Matrix3d P = NearestRotation(noisy);
    EXPECT_NEAR(P.determinant(), 1.0, 1e-14);
    EXPECT_LT((P - R).norm(), 1e-5);  // the projection removes the symmetric part of the noise
    EXPECT_NEAR(NearestRotation(-R).determinant(), 1.0, 1e-14);  // a reflection gives a proper rotation
    const Eigen::Vector3d d = 0.1 * w.normalized();
    if (w.norm() > 0.0 && w.norm() < 3.0) {
      EXPECT_NEAR(RotationAngle(Exp(d) * R, R), 0.1, 1e-14);
    }
  }
}

}  // namespace
}  // namespace imav
