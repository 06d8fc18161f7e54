#include <gtest/gtest.h>

#include "imav_common/camera_model.h"
#include "imav_common/tf_conversions.h"

namespace imav {
namespace {

TEST(TfConversions, PoseAndTransformRoundTrip) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = RotationFromRpy(0.3, -0.2, 2.5);
  pose.translation() = Eigen::Vector3d(1.5, -2.0, 0.7);
  EXPECT_TRUE(FromPoseMsg(ToPoseMsg(pose)).isApprox(pose, 1e-12));
  EXPECT_TRUE(FromTransformMsg(ToTransformMsg(pose)).isApprox(pose, 1e-12));
  const geometry_msgs::Pose msg = ToPoseMsg(pose);
  EXPECT_DOUBLE_EQ(msg.position.x, 1.5);
  // A rotation of pi about z has w = 0 and z = +-1: the message must say so.
  Eigen::Isometry3d half_turn = Eigen::Isometry3d::Identity();
  half_turn.linear() = RotationFromRpy(0.0, 0.0, M_PI);
  EXPECT_NEAR(std::abs(ToPoseMsg(half_turn).orientation.z), 1.0, 1e-12);
}

}  // namespace
}  // namespace imav
