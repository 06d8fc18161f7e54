// The simulator's outputs as ROS messages, and cmd_vel in. Each returns a fresh message to
// publish as a shared pointer and never touch again (zero copy in the nodelet manager).
#pragma once

#include <ardrone_autonomy/Navdata.h>
#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/Twist.h>
#include <imav_msgs/Collision.h>
#include <imav_msgs/LandmarkDetections.h>
#include <imav_msgs/Navdata.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/Range.h>

#include "imav_sim/sensor_link.h"
#include "imav_sim/simulator.h"

namespace imav::sim {

uint8_t NavdataState(FlightState state);
VelocityCommand FromTwist(const geometry_msgs::Twist& twist);

sensor_msgs::ImuPtr ToImuMsg(const ImuSample& s, double orientation_sigma);
imav_msgs::NavdataPtr ToNavdataMsg(const NavdataSample& s);
// The same in the real driver's own message (driver_format): state as the driver's code (a crash
// is 0, unknown, as the drone reports an emergency), frame ardrone_base_link.
ardrone_autonomy::NavdataPtr ToDriverNavdataMsg(const NavdataSample& s);
sensor_msgs::RangePtr ToRangeMsg(const SonarSample& s, const SonarParams& params);
nav_msgs::OdometryPtr ToOdometryMsg(const GroundTruthSample& s);
geometry_msgs::TransformStamped ToTransformStamped(const GroundTruthSample& s);
imav_msgs::CollisionPtr ToCollisionMsg(const CollisionEvent& e);
// Moves the frame's pixels into the message (the frame's buffer is left empty).
// The frame's image (moved out of it), malformed as `corruption` says (the corrupt-images fault).
sensor_msgs::ImagePtr ToImageMsg(CameraFrame* frame, const CameraModel& camera,
                                 Corruption corruption = Corruption::kNone);
imav_msgs::LandmarkDetectionsPtr ToCornersMsg(const CameraFrame& frame, const CameraModel& camera);
sensor_msgs::CameraInfo ToCameraInfo(const CameraModel& camera);

}  // namespace imav::sim
