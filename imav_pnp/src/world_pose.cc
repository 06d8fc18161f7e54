#include "imav_pnp/world_pose.h"

#include "imav_common/so3.h"

namespace imav::pnp {

WorldPose BodyInWorld(const Eigen::Matrix3d& R_cw, const Eigen::Vector3d& t_cw, const Matrix6d& cov_wt,
                      const Eigen::Isometry3d& body_to_camera) {
  const Eigen::Isometry3d camera_to_body = body_to_camera.inverse();
  const Eigen::Matrix3d R_cb = camera_to_body.linear();
  const Eigen::Vector3d t_cb = camera_to_body.translation();
  WorldPose out;
  out.R_world_body = R_cw.transpose() * R_cb;
  out.p_world_body = R_cw.transpose() * (t_cb - t_cw);
  Matrix6d J = Matrix6d::Zero();  // d (p, theta) / d (w, dt)
  J.block<3, 3>(0, 0) = R_cw.transpose() * Hat(t_cb - t_cw);
  J.block<3, 3>(0, 3) = -R_cw.transpose();
  J.block<3, 3>(3, 0) = -R_cw.transpose();
  out.covariance = J * cov_wt * J.transpose();
  out.covariance = 0.5 * (out.covariance + out.covariance.transpose());
  return out;
}

}  // namespace imav::pnp
