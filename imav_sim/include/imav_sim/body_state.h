// The drone's rigid-body state, as the physics integrates it.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace imav::sim {

struct BodyState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();                // base_link origin in world, m
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();   // base_link -> world
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();                // world frame, m/s
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();        // body frame, rad/s

  Eigen::Isometry3d BaseInWorld() const {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = orientation.toRotationMatrix();
    t.translation() = position;
    return t;
  }
};

// Roll, pitch, yaw (fixed axes x-y-z, REP-103: pitch positive nose down) of a rotation.
Eigen::Vector3d RollPitchYaw(const Eigen::Matrix3d& r);

}  // namespace imav::sim
