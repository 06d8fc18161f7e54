// Initial attitude: roll and pitch from the accelerometer at rest, yaw from elsewhere (the pose).
// At rest the accelerometer measures f = R^T (0, 0, g), so roll = atan2(f_y, f_z) and
// pitch = atan2(-f_x, sqrt(f_y^2 + f_z^2)) (ZYX Euler angles, R = Rz(yaw) Ry(pitch) Rx(roll)).
#pragma once

#include <deque>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "imav_ekf/params.h"
#include "imav_ekf/state.h"

namespace imav::ekf {

// The mean specific force of the samples in [t_end - window, t_end] when they show the body at
// rest (see InitParams), with at least 5 samples; false otherwise.
bool MeanForceAtRest(const std::deque<ImuSample>& imu, double t_end, const InitParams& cfg, double gravity,
                     Eigen::Vector3d* mean_force);

// Body-to-world attitude with roll and pitch levelled from f and the given yaw.
Eigen::Quaterniond LevelledAttitude(const Eigen::Vector3d& f, double yaw);

// ZYX yaw of a body-to-world rotation.
double YawOf(const Eigen::Quaterniond& q);

}  // namespace imav::ekf
