#include "imav_pnp/kabsch.h"

#include <gtest/gtest.h>

#include <random>

#include "imav_common/so3.h"
#include "imav_pnp/synthetic.h"

namespace imav::pnp {
namespace {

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
