// Message conversions of the mission nodelet (the only place ROS types meet the core's).
#pragma once

#include <imav_msgs/FilterStatus.h>
#include <imav_msgs/LandmarkDetections.h>
#include <imav_msgs/MissionState.h>
#include <imav_msgs/Navdata.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>

#include <string>

#include "imav_mission/controller.h"
#include "imav_mission/state_machine.h"

namespace imav::mission {

// World pose and velocity from an Odometry whose twist is in child_frame_id (REP-105: body),
// rotated into the pose's frame. False with a reason when a value is not finite or the
// quaternion is not unit.
bool StateFromOdometry(const nav_msgs::Odometry& odom, State* state, std::string* error);

FilterHealth HealthFromStatus(const imav_msgs::FilterStatus& status);
Flight FlightFromNavdata(const imav_msgs::Navdata& navdata);

// The ids of the landmarks detected in one image (any of "door", "window").
void SeenLandmarks(const imav_msgs::LandmarkDetections& detections, bool* door, bool* window);

geometry_msgs::Twist TwistFromCommand(const Command& cmd);

}  // namespace imav::mission
