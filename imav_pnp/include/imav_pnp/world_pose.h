// From a PnP solution to the pose of a body (the drone's base_link, or the camera itself) in the
// world, with its covariance in the order and convention ROS messages use.
//
// Input: x_cam = R_cw X_world + t_cw with a 6x6 covariance of (w, dt), R_cw = Exp(w) R_cw0 (pnp.h),
// and the mount body_to_camera (p_body = body_to_camera * p_camera; tf's base_link ->
// front_camera_optical). Output: the body pose in the world (R_wb, p_wb) and its covariance in
// REP-103 / geometry_msgs/PoseWithCovariance order (x, y, z, rotation about x, y, z), where the
// rotation part is a small rotation about the FIXED world axes: R_wb = Exp(theta) R_wb0,
// theta = (rot_x, rot_y, rot_z). (For small angles this equals roll/pitch/yaw increments only at
// zero attitude; consumers should treat it as a world-frame rotation-vector error.)
//
// First order: with T_cb = body_to_camera^-1 = (R_cb, t_cb),
//   p_wb = R_cw^T (t_cb - t_cw)   ->  dp = R_cw0^T [t_cb - t_cw0]x w - R_cw0^T dt
//   R_wb = R_cw^T R_cb            ->  theta = -R_cw0^T w
#pragma once

#include <Eigen/Geometry>

#include "imav_pnp/pnp.h"

namespace imav::pnp {

struct WorldPose {
  Eigen::Matrix3d R_world_body = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_world_body = Eigen::Vector3d::Zero();
  Matrix6d covariance = Matrix6d::Zero();  // x, y, z, rot_x, rot_y, rot_z (world axes)
};

WorldPose BodyInWorld(const Eigen::Matrix3d& R_cw, const Eigen::Vector3d& t_cw, const Matrix6d& cov_wt,
                      const Eigen::Isometry3d& body_to_camera);

}  // namespace imav::pnp
