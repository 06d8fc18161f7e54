// Topic names of the driver adapter and the safety layer (the stack's others: imav_common/names.h).
#pragma once

namespace imav::driver::topics {
constexpr const char* kDriverNavdata = "ardrone/navdata";   // ardrone_autonomy/Navdata (the driver's)
constexpr const char* kAdaptedNavdata = "adapter/navdata";  // imav_msgs/Navdata, for the EKF and mission
}  // namespace imav::driver::topics
