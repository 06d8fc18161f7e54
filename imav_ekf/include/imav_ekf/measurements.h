// The measurements the filter fuses, as the core sees them (SI units, time in seconds).
#pragma once

#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "imav_ekf/params.h"
#include "imav_ekf/state.h"

namespace imav::ekf {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

// The drone's base_link pose in world (from PnP). cov is in ROS order: x, y, z (world, m), then
// rotation about the fixed world X, Y, Z axes (rad): the true orientation is Exp(phi) * q.
struct PoseMeasurement {
  double t = 0.0;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  Matrix6d cov = Matrix6d::Identity();
  double time_sigma = -1.0;  // s: how well its moment is known; < 0: the input's pose_time_sigma
  double range = 0.0;        // m from the camera to the landmarks seen (0: unknown), for the offset's sigma
};

// Ultrasound range along the body's -z axis to the floor (world z = 0), m.
struct AltitudeMeasurement {
  double t = 0.0;
  double range = 0.0;
};

// The on-board velocity estimate in base_link, m/s.
struct VelocityMeasurement {
  double t = 0.0;
  Eigen::Vector3d v_body = Eigen::Vector3d::Zero();
};

// Each returns an empty string when the input is usable, else why not. CheckPose normalises a
// quaternion whose norm is within 1e-3 of one and refuses any other.
std::string CheckImu(const ImuSample& s);
std::string CheckPose(PoseMeasurement& m);
std::string CheckAltitude(const AltitudeMeasurement& m, const AltitudeInput& cfg);
std::string CheckVelocity(const VelocityMeasurement& m);

}  // namespace imav::ekf
