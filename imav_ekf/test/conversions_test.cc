// Message conversions: units, covariance order and frames.
#include <gtest/gtest.h>

#include "imav_common/names.h"
#include "imav_common/so3.h"
#include "imav_ekf/ros/conversions.h"

namespace imav::ekf {
namespace {

TEST(Conversions, PoseCovarianceIsReadRowMajorInRosOrder) {
  geometry_msgs::PoseWithCovariance m;
  m.pose.position.x = 1.0;
  m.pose.orientation.w = 1.0;
  for (int i = 0; i < 36; ++i) m.covariance[i] = i;
  const PoseMeasurement p = FromPoseWithCovariance(m, 12.5);
  EXPECT_EQ(p.t, 12.5);
  EXPECT_EQ(p.p.x(), 1.0);
  EXPECT_EQ(p.cov(0, 1), 1.0);   // row 0, column 1
  EXPECT_EQ(p.cov(1, 0), 6.0);
  EXPECT_EQ(p.cov(5, 3), 33.0);  // rotation about z, rotation about x
}

TEST(Conversions, NavdataVelocityIsMillimetresPerSecond) {
  imav_msgs::Navdata n;
  n.header.stamp.fromSec(3.0);
  n.vx = 1500.0f;
  n.vy = -250.0f;
  n.vz = 10.0f;
  const VelocityMeasurement v = FromNavdata(n);
  EXPECT_NEAR((v.v_body - Eigen::Vector3d(1.5, -0.25, 0.01)).norm(), 0.0, 1e-6);
  EXPECT_EQ(v.t, 3.0);
}

// The attitude block of the odometry is in world axes: phi = R dtheta, so a body-frame variance
// about body x only, with the body yawed 90 deg, becomes a variance about world y.
TEST(Conversions, OdometryCovarianceAndTwistFrames) {
  Estimate e;
  e.t = 4.0;
  e.x.q = ExpQ(Eigen::Vector3d(0, 0, M_PI / 2));
  e.x.v = Eigen::Vector3d(0.0, 1.0, 0.0);  // world +y = body +x after the yaw
  e.P = ErrorCov::Identity() * 1e-6;
  e.P(kTh, kTh) = 0.01;
  e.P(kV, kV) = 0.04;                      // world x = body -y
  const nav_msgs::Odometry o = ToOdometry(e, 1e-5);
  EXPECT_EQ(o.header.frame_id, frames::kWorld);
  EXPECT_EQ(o.child_frame_id, frames::kBase);
  EXPECT_NEAR(o.pose.covariance[6 * 4 + 4], 0.01, 1e-12);  // rotation about world y
  EXPECT_NEAR(o.pose.covariance[6 * 3 + 3], 1e-6, 1e-12);
  EXPECT_NEAR(o.twist.twist.linear.x, 1.0, 1e-12);
  EXPECT_NEAR(o.twist.twist.linear.y, 0.0, 1e-12);
  EXPECT_NEAR(o.twist.covariance[6 * 1 + 1], 0.04, 1e-12);  // body y
  EXPECT_NEAR(o.twist.covariance[6 * 3 + 3], 1e-6 + 1e-5, 1e-12);
}

TEST(Conversions, InnovationCarriesOnlyTheFusedAxes) {
  UpdateOutcome u;
  u.used = true;
  u.accepted = false;
  u.dof = 3;
  u.nis = 42.0;
  u.gate = 11.3;
  u.innovation << 1, 2, 3, 9, 9, 9;
  const imav_msgs::FilterInnovation m = ToInnovation(Input::kVelocity, u, 2.0);
  EXPECT_EQ(m.input, "velocity");
  ASSERT_EQ(m.innovation.size(), 3u);
  EXPECT_EQ(m.innovation[2], 3.0);
  EXPECT_FALSE(m.accepted);
  EXPECT_EQ(m.nis, 42.0);
}

}  // namespace
}  // namespace imav::ekf
