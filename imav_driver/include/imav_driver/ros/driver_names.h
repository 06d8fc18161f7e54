// Topic names of the driver adapter and the safety layer (the stack's others: imav_common/names.h).
#pragma once

namespace imav::driver::topics {
constexpr const char* kDriverNavdata = "ardrone/navdata";   // ardrone_autonomy/Navdata (the driver's)
constexpr const char* kAdaptedNavdata = "adapter/navdata";  // imav_msgs/Navdata, for the EKF and mission
// The mission's commands, remapped to the safety gate, which alone commands the driver.
constexpr const char* kAutonomyCmdVel = "autonomy/cmd_vel";    // geometry_msgs/Twist
constexpr const char* kAutonomyTakeoff = "autonomy/takeoff";   // std_msgs/Empty
constexpr const char* kAutonomyLand = "autonomy/land";         // std_msgs/Empty
constexpr const char* kManualCmdVel = "cmd_vel_manual";        // geometry_msgs/Twist: the pilot's
constexpr const char* kResetRequest = "safety/reset_drone";    // std_msgs/Empty: forwarded on the ground only
constexpr const char* kSafetyState = "safety/state";           // std_msgs/String, latched
}  // namespace imav::driver::topics
