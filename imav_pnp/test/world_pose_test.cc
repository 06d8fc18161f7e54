// BodyInWorld's pose and covariance against finite differences of the exact composition.
#include "imav_pnp/world_pose.h"

#include <gtest/gtest.h>

#include "imav_common/so3.h"
#include "imav_pnp/synthetic.h"

namespace imav::pnp {
namespace {

TEST(WorldPose, ComposesTheMountAndPropagatesTheCovariance) {
  std::mt19937_64 rng(41);
  Eigen::Isometry3d body_to_camera = Eigen::Isometry3d::Identity();
  body_to_camera.linear() = RandomRotation(rng);
  body_to_camera.translation() = Eigen::Vector3d(0.21, -0.02, 0.05);
  const Eigen::Matrix3d R_wb_true = RandomRotation(rng);
  const Eigen::Vector3d p_wb_true(9.0, -1.0, 1.4);
  // The camera pose these imply: T_wc = T_wb * T_bc, and x_cam = R_cw X + t_cw.
  const Eigen::Matrix3d R_wc = R_wb_true * body_to_camera.linear();
  const Eigen::Vector3d p_wc = R_wb_true * body_to_camera.translation() + p_wb_true;
  const Eigen::Matrix3d R_cw = R_wc.transpose();
  const Eigen::Vector3d t_cw = -R_cw * p_wc;

  Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Random();
  const Matrix6d cov = A * A.transpose() * 1e-3 + Matrix6d::Identity() * 1e-4;
  const WorldPose out = BodyInWorld(R_cw, t_cw, cov, body_to_camera);
  EXPECT_LT(RotationAngle(out.R_world_body, R_wb_true), 1e-12);
  EXPECT_LT((out.p_world_body - p_wb_true).norm(), 1e-12);

  Matrix6d J;  // numeric d (p, theta) / d (w, dt)
  const double h = 1e-7;
  for (int i = 0; i < 6; ++i) {
    Eigen::Matrix<double, 6, 1> d = Eigen::Matrix<double, 6, 1>::Zero();
    d(i) = h;
    const WorldPose plus = BodyInWorld(Exp(d.head<3>()) * R_cw, t_cw + d.tail<3>(), cov, body_to_camera);
    const WorldPose minus = BodyInWorld(Exp(-d.head<3>()) * R_cw, t_cw - d.tail<3>(), cov, body_to_camera);
    J.block<3, 1>(0, i) = (plus.p_world_body - minus.p_world_body) / (2 * h);
    J.block<3, 1>(3, i) = Log(plus.R_world_body * minus.R_world_body.transpose()) / (2 * h);  // world-fixed axes
  }
  const Matrix6d expected = J * cov * J.transpose();
  EXPECT_LT((out.covariance - expected).norm(), 1e-6 * expected.norm());
}

}  // namespace
}  // namespace imav::pnp
