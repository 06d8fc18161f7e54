// Between ROS messages and the filter core: inputs in, estimate and health out. Free functions so
// the nodelet stays glue and the conversions are tested on their own.
#pragma once

#include <string>

#include <geometry_msgs/PoseWithCovariance.h>
#include <imav_msgs/FilterInnovation.h>
#include <imav_msgs/FilterStatus.h>
#include <imav_msgs/Navdata.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/Imu.h>

#include "imav_ekf/filter.h"

namespace imav::ekf {

ImuSample FromImuMsg(const sensor_msgs::Imu& m);
// The pose of a PnpEstimate's base_in_world (covariance row-major, ROS order) at stamp t; range: the
// estimate's range_m (0: unknown).
PoseMeasurement FromPoseWithCovariance(const geometry_msgs::PoseWithCovariance& m, double t, double range = 0.0);
// Navdata's body velocity, mm/s -> m/s.
VelocityMeasurement FromNavdata(const imav_msgs::Navdata& m);

// The estimate as odometry: pose in world with the covariance in ROS order (rotation about the
// world axes), twist in base_link. gyro_white_variance: per-sample gyro noise variance, (rad/s)^2.
nav_msgs::Odometry ToOdometry(const Estimate& e, double gyro_white_variance);

imav_msgs::FilterStatus ToStatus(const Ekf& ekf, double now, double last_frame_stamp, const std::string& message);

imav_msgs::FilterInnovation ToInnovation(Input input, const UpdateOutcome& outcome, double stamp);

}  // namespace imav::ekf
