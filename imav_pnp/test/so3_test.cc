#include "imav_pnp/so3.h"

#include <gtest/gtest.h>

#include <random>

#include "imav_pnp/kabsch.h"
#include "imav_pnp/synthetic.h"

namespace imav::pnp {
namespace {

TEST(So3, ExpLogRoundTripIncludingNearZeroAndNearPi) {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> n(0.0, 1.0);
  for (double angle : {0.0, 1e-12, 1e-7, 0.3, 2.0, M_PI - 1e-6, M_PI - 1e-9}) {
    for (int k = 0; k < 20; ++k) {
      const Eigen::Vector3d axis = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
      const Eigen::Vector3d w = angle * axis;
      const Eigen::Matrix3d R = Exp(w);
      EXPECT_NEAR((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-14);
      EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
      EXPECT_LT((Exp(Log(R)) - R).norm(), 1e-13) << "angle " << angle;
      if (angle < M_PI - 1e-3) {  // near pi, w and -w are the same rotation
        EXPECT_LT((Log(R) - w).norm(), 1e-12) << "angle " << angle;
      }
    }
  }
}

TEST(So3, LeftJacobianInverseMatchesFiniteDifferences) {
  std::mt19937_64 rng(2);
  for (int k = 0; k < 30; ++k) {
    const Eigen::Matrix3d R = RandomRotation(rng);
    const Eigen::Vector3d w = Log(R);
    Eigen::Matrix3d numeric;
    const double h = 1e-6;
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d d = h * Eigen::Vector3d::Unit(i);
      numeric.col(i) = (Log(Exp(d) * R) - Log(Exp(-d) * R)) / (2 * h);
    }
    if (w.norm() < M_PI - 0.05) {  // finite differences across the cut at pi are meaningless
      EXPECT_LT((numeric - LeftJacobianInverse(w)).norm(), 1e-7);
    }
  }
}

TEST(Kabsch, ProperRotationForCoplanarPointsInAnyPlane) {
  // A vertical façade in a Z-up world far from the origin: the case where negating a fixed column
  // of R (the authors' fix) returns a reflection.
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int k = 0; k < 50; ++k) {
    Eigen::Matrix3Xd src(3, 6);
    for (int j = 0; j < 6; ++j) src.col(j) = Eigen::Vector3d(500.0, u(rng), u(rng));
    const Eigen::Matrix3d R_true = RandomRotation(rng);
    const Eigen::Vector3d t_true(u(rng), u(rng), 10.0);
    const Eigen::Matrix3Xd dst = (R_true * src).colwise() + t_true;
    Eigen::Matrix3d R;
    Eigen::Vector3d t;
    ASSERT_TRUE(AlignRigid(src, dst, &R, &t));
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
    EXPECT_LT(RotationAngle(R, R_true), 1e-9);
    EXPECT_LT((t - t_true).norm(), 1e-7);
  }
}

}  // namespace
}  // namespace imav::pnp
