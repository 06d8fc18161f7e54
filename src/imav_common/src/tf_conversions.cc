#include "imav_common/tf_conversions.h"

namespace imav {

geometry_msgs::Transform ToTransformMsg(const Eigen::Isometry3d& a_to_b) {
  geometry_msgs::Transform t;
  t.translation.x = a_to_b.translation().x();
  t.translation.y = a_to_b.translation().y();
  t.translation.z = a_to_b.translation().z();
  const Eigen::Quaterniond q(a_to_b.linear());
  t.rotation.x = q.x();
  t.rotation.y = q.y();
  t.rotation.z = q.z();
  t.rotation.w = q.w();
  return t;
}

geometry_msgs::Pose ToPoseMsg(const Eigen::Isometry3d& pose) {
  const geometry_msgs::Transform t = ToTransformMsg(pose);
  geometry_msgs::Pose p;
  p.position.x = t.translation.x;
  p.position.y = t.translation.y;
  p.position.z = t.translation.z;
  p.orientation = t.rotation;
  return p;
}

Eigen::Isometry3d FromPoseMsg(const geometry_msgs::Pose& pose) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  out.linear() = Eigen::Quaterniond(pose.orientation.w, pose.orientation.x, pose.orientation.y, pose.orientation.z)
                     .normalized()
                     .toRotationMatrix();
  return out;
}

Eigen::Isometry3d FromTransformMsg(const geometry_msgs::Transform& transform) {
  geometry_msgs::Pose p;
  p.position.x = transform.translation.x;
  p.position.y = transform.translation.y;
  p.position.z = transform.translation.z;
  p.orientation = transform.rotation;
  return FromPoseMsg(p);
}

}  // namespace imav
