#include "imav_ekf/ros/conversions.h"

#include "imav_common/names.h"

namespace imav::ekf {

ImuSample FromImuMsg(const sensor_msgs::Imu& m) {
  ImuSample s;
  s.t = m.header.stamp.toSec();
  s.gyro = Eigen::Vector3d(m.angular_velocity.x, m.angular_velocity.y, m.angular_velocity.z);
  s.accel = Eigen::Vector3d(m.linear_acceleration.x, m.linear_acceleration.y, m.linear_acceleration.z);
  return s;
}

PoseMeasurement FromPoseWithCovariance(const geometry_msgs::PoseWithCovariance& m, double t, double range) {
  PoseMeasurement p;
  p.t = t;
  p.range = range;
  p.p = Eigen::Vector3d(m.pose.position.x, m.pose.position.y, m.pose.position.z);
  // Not normalised here: CheckPose refuses a quaternion that is not (nearly) unit.
  p.q = Eigen::Quaterniond(m.pose.orientation.w, m.pose.orientation.x, m.pose.orientation.y, m.pose.orientation.z);
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) p.cov(r, c) = m.covariance[6 * r + c];
  }
  return p;
}

VelocityMeasurement FromNavdata(const imav_msgs::Navdata& m) {
  VelocityMeasurement v;
  v.t = m.header.stamp.toSec();
  v.v_body = Eigen::Vector3d(m.vx, m.vy, m.vz) / 1000.0;
  return v;
}

nav_msgs::Odometry ToOdometry(const Estimate& e, double gyro_white_variance) {
  nav_msgs::Odometry o;
  o.header.stamp.fromSec(e.t);
  o.header.frame_id = frames::kWorld;
  o.child_frame_id = frames::kBase;
  o.pose.pose.position.x = e.x.p.x();
  o.pose.pose.position.y = e.x.p.y();
  o.pose.pose.position.z = e.x.p.z();
  o.pose.pose.orientation.w = e.x.q.w();
  o.pose.pose.orientation.x = e.x.q.x();
  o.pose.pose.orientation.y = e.x.q.y();
  o.pose.pose.orientation.z = e.x.q.z();
  const Eigen::Matrix3d R = e.x.q.toRotationMatrix();
  // Pose covariance: the body-frame attitude error maps to world axes by R (phi = R dtheta).
  Eigen::Matrix<double, 6, 6> J = Eigen::Matrix<double, 6, 6>::Zero();
  J.block<3, 3>(0, 0).setIdentity();
  J.block<3, 3>(3, 3) = R;
  Eigen::Matrix<double, 6, 6> Ppose;
  Ppose << e.P.block<3, 3>(kP, kP), e.P.block<3, 3>(kP, kTh), e.P.block<3, 3>(kTh, kP), e.P.block<3, 3>(kTh, kTh);
  const Eigen::Matrix<double, 6, 6> pose_cov = J * Ppose * J.transpose();
  // Twist in base_link: v_body = R^T v; the rate is the bias-corrected gyro.
  const Eigen::Vector3d v_body = R.transpose() * e.x.v;
  const Eigen::Matrix3d v_cov = R.transpose() * e.P.block<3, 3>(kV, kV) * R;
  const Eigen::Matrix3d w_cov =
      e.P.block<3, 3>(kBg, kBg) + Eigen::Matrix3d::Identity() * gyro_white_variance;
  o.twist.twist.linear.x = v_body.x();
  o.twist.twist.linear.y = v_body.y();
  o.twist.twist.linear.z = v_body.z();
  o.twist.twist.angular.x = e.angular_velocity.x();
  o.twist.twist.angular.y = e.angular_velocity.y();
  o.twist.twist.angular.z = e.angular_velocity.z();
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) {
      o.pose.covariance[6 * r + c] = pose_cov(r, c);
      o.twist.covariance[6 * r + c] = r < 3 && c < 3 ? v_cov(r, c) : r >= 3 && c >= 3 ? w_cov(r - 3, c - 3) : 0.0;
    }
  }
  return o;
}

imav_msgs::FilterStatus ToStatus(const Ekf& ekf, double now, double last_frame_stamp, const std::string& message) {
  imav_msgs::FilterStatus s;
  s.header.stamp.fromSec(std::max(0.0, now));
  s.header.frame_id = frames::kWorld;
  switch (ekf.state()) {
    case FilterState::kUninitialised: s.state = imav_msgs::FilterStatus::UNINITIALISED; break;
    case FilterState::kRunning: s.state = imav_msgs::FilterStatus::RUNNING; break;
    case FilterState::kLost: s.state = imav_msgs::FilterStatus::LOST; break;
  }
  s.message = message;
  s.last_frame_stamp.fromSec(std::max(0.0, last_frame_stamp));
  const FilterCounters c = ekf.counters();
  const auto k = [](Input i) { return static_cast<int>(i); };
  s.pose_accepted = c.updates.accepted[k(Input::kPose)];
  s.pose_rejected = c.updates.rejected[k(Input::kPose)];
  s.altitude_accepted = c.updates.accepted[k(Input::kAltitude)];
  s.altitude_rejected = c.updates.rejected[k(Input::kAltitude)];
  s.velocity_accepted = c.updates.accepted[k(Input::kVelocity)];
  s.velocity_rejected = c.updates.rejected[k(Input::kVelocity)];
  s.dropped_too_old = c.dropped_too_old;
  s.resets = c.resets;
  s.imu_glitches = c.imu_glitches;
  s.imu_spikes = c.imu_spikes;
  if (ekf.state() == FilterState::kRunning) {
    const Estimate e = ekf.estimate();
    s.gyro_noise_scale = e.gyro_noise_scale;
    s.accel_noise_scale = e.accel_noise_scale;
  }
  s.last_pose_nis = c.updates.last[k(Input::kPose)].nis;
  s.last_altitude_nis = c.updates.last[k(Input::kAltitude)].nis;
  s.last_velocity_nis = c.updates.last[k(Input::kVelocity)].nis;
  s.position_sigma_max = ekf.state() == FilterState::kRunning ? PositionSigmaMax(ekf.estimate().P) : 0.0;
  return s;
}

imav_msgs::FilterInnovation ToInnovation(Input input, const UpdateOutcome& outcome, double stamp) {
  imav_msgs::FilterInnovation m;
  m.header.stamp.fromSec(std::max(0.0, stamp));
  m.header.frame_id = frames::kWorld;
  m.input = InputName(input);
  for (int i = 0; i < outcome.dof; ++i) {
    m.innovation.push_back(outcome.innovation(i));
    m.innovation_sigma.push_back(outcome.innovation_sigma(i));
  }
  m.nis = outcome.nis;
  m.dof = static_cast<uint32_t>(outcome.dof);
  m.gate = outcome.gate;
  m.accepted = outcome.accepted;
  return m;
}

}  // namespace imav::ekf
