#include "imav_mission/mission_messages.h"

#include <Eigen/Geometry>
#include <cmath>

namespace imav::mission {

bool StateFromOdometry(const nav_msgs::Odometry& odom, State* state, std::string* error) {
  const auto& p = odom.pose.pose.position;
  const auto& q = odom.pose.pose.orientation;
  const auto& v = odom.twist.twist.linear;
  const Eigen::Vector3d position(p.x, p.y, p.z);
  const Eigen::Vector3d velocity_body(v.x, v.y, v.z);
  const Eigen::Quaterniond rotation(q.w, q.x, q.y, q.z);
  if (!position.allFinite() || !velocity_body.allFinite() || !rotation.coeffs().allFinite()) {
    *error = "odometry with a value that is not finite";
    return false;
  }
  if (std::abs(rotation.norm() - 1.0) > 1e-3) {
    *error = "odometry orientation is not a unit quaternion (norm " + std::to_string(rotation.norm()) + ")";
    return false;
  }
  const Eigen::Matrix3d world_from_body = rotation.normalized().toRotationMatrix();
  state->position = position;
  state->velocity = world_from_body * velocity_body;
  state->yaw = std::atan2(world_from_body(1, 0), world_from_body(0, 0));
  return true;
}

FilterHealth HealthFromStatus(const imav_msgs::FilterStatus& status) {
  switch (status.state) {
    case imav_msgs::FilterStatus::RUNNING: return FilterHealth::kRunning;
    case imav_msgs::FilterStatus::LOST: return FilterHealth::kLost;
    default: return FilterHealth::kUninitialised;
  }
}

Flight FlightFromNavdata(const imav_msgs::Navdata& navdata) {
  switch (navdata.state) {
    case imav_msgs::Navdata::LANDED:
    case imav_msgs::Navdata::INITED: return Flight::kLanded;
    case imav_msgs::Navdata::TAKING_OFF: return Flight::kTakingOff;
    case imav_msgs::Navdata::FLYING:
    case imav_msgs::Navdata::HOVERING:
    case imav_msgs::Navdata::GOTO_FIX_POINT: return Flight::kFlying;
    case imav_msgs::Navdata::LANDING: return Flight::kLanding;
    case imav_msgs::Navdata::CRASHED: return Flight::kCrashed;
    default: return Flight::kUnknown;
  }
}

void SeenLandmarks(const imav_msgs::LandmarkDetections& detections, bool* door, bool* window) {
  *door = *window = false;
  for (const auto& lm : detections.landmarks) {
    if (lm.id == imav_msgs::Landmark::DOOR) *door = true;
    if (lm.id == imav_msgs::Landmark::WINDOW) *window = true;
  }
}

geometry_msgs::Twist TwistFromCommand(const Command& cmd) {
  geometry_msgs::Twist twist;
  twist.linear.x = cmd.forward;
  twist.linear.y = cmd.left;
  twist.linear.z = cmd.up;
  twist.angular.z = cmd.yaw_rate;
  return twist;
}

}  // namespace imav::mission
