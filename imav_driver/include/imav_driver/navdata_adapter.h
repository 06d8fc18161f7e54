// The AR.Drone driver's navdata (ardrone_autonomy/Navdata, its units) -> what the stack consumes:
// the stack's navdata (imav_msgs/Navdata: the same units, state as a byte) and the altitude in
// metres for the EKF, which the real driver publishes nowhere else (it has no sonar topic).
//
// Units in and out, as the driver sends them: attitude in degrees, velocities in mm/s (body frame,
// the drone's on-board estimate), accelerations in g, altd in mm (the ultrasound altitude; the
// driver's message comment says cm, its values are mm). ROS-free.
#pragma once

#include <cstdint>
#include <string>

namespace imav::driver {

// The driver's state codes (ardrone_autonomy's Navdata comment; the Parrot SDK's ctrl states).
enum class DriverState : uint32_t {
  kUnknown = 0, kInited = 1, kLanded = 2, kFlying = 3, kHovering = 4, kTest = 5,
  kTakingOff = 6, kGotoFixPoint = 7, kLanding = 8, kLooping = 9,
};
constexpr uint32_t kMaxDriverState = 9;

struct DriverNavdata {
  uint32_t state = 0;
  float battery_percent = 0;
  float rot_x_deg = 0, rot_y_deg = 0, rot_z_deg = 0;  // roll, pitch, yaw
  int32_t altd_mm = 0;
  float vx_mm_s = 0, vy_mm_s = 0, vz_mm_s = 0;
  float ax_g = 0, ay_g = 0, az_g = 0;
};

struct AdapterOptions {
  // The ultrasound's valid range (m): outside it the altitude is reported as REP-117's -inf (too
  // near) or +inf (no echo), which the EKF skips. The AR.Drone's sensor reads about 0.2-3 m.
  double min_altitude_m = 0.2;
  double max_altitude_m = 3.0;
  // A body speed above this (m/s) is no flight of an AR.Drone (it tops out near 5 m/s): refused.
  double max_speed_m_s = 15.0;
};

struct StackNavdata {
  uint8_t state = 0;             // the state code of imav_msgs/Navdata (the driver's numbering, 0..9)
  float battery_percent = 0;
  float rot_x_deg = 0, rot_y_deg = 0, rot_z_deg = 0;
  int32_t altd_mm = 0;
  float vx_mm_s = 0, vy_mm_s = 0, vz_mm_s = 0;
  float ax_g = 0, ay_g = 0, az_g = 0;
  // The altimeter's range along the body's down axis (m): altd / (cos roll cos pitch), or -inf /
  // +inf outside the sensor's range.
  double altitude_m = 0;
};

// An empty string when `options` are usable, else what is wrong.
std::string ValidateOptions(const AdapterOptions& options);

// False, with `error` naming the field and its value, for a state code the driver never sends, a
// value that is not finite, a negative altd, a battery outside 0-100 % or an impossible speed;
// `out` is then untouched. Never produces NaN.
bool AdaptNavdata(const DriverNavdata& in, const AdapterOptions& options, StackNavdata* out, std::string* error);

// Whether the drone is in the air by its state (taking off, flying, hovering, landing, ...):
// everything but unknown, inited and landed (a code outside 0..9 counts as in flight).
bool InFlight(uint32_t driver_state);

}  // namespace imav::driver
