// Eigen to geometry_msgs conversions shared by the stack's nodelets.
#pragma once

#include <geometry_msgs/Pose.h>
#include <geometry_msgs/Transform.h>

#include <Eigen/Geometry>

namespace imav {
geometry_msgs::Transform ToTransformMsg(const Eigen::Isometry3d& a_to_b);
geometry_msgs::Pose ToPoseMsg(const Eigen::Isometry3d& pose);
Eigen::Isometry3d FromPoseMsg(const geometry_msgs::Pose& pose);
Eigen::Isometry3d FromTransformMsg(const geometry_msgs::Transform& transform);
}  // namespace imav
