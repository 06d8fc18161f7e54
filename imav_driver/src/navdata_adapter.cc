#include "imav_driver/navdata_adapter.h"

#include <cmath>
#include <limits>
#include <sstream>

namespace imav::driver {

std::string ValidateOptions(const AdapterOptions& o) {
  if (!(std::isfinite(o.min_altitude_m) && o.min_altitude_m >= 0.0)) return "min_altitude_m must be finite and >= 0";
  if (!(std::isfinite(o.max_altitude_m) && o.max_altitude_m > o.min_altitude_m)) {
    return "max_altitude_m must be finite and > min_altitude_m";
  }
  if (!(std::isfinite(o.max_speed_m_s) && o.max_speed_m_s > 0.0)) return "max_speed_m_s must be finite and > 0";
  return "";
}

namespace {

bool Finite(const char* name, float value, std::string* error) {
  if (std::isfinite(value)) return true;
  std::ostringstream s;
  s << "navdata field " << name << " is not finite (" << value << ")";
  *error = s.str();
  return false;
}

}  // namespace

bool AdaptNavdata(const DriverNavdata& in, const AdapterOptions& options, StackNavdata* out, std::string* error) {
  if (in.state > kMaxDriverState) {
    *error = "navdata state " + std::to_string(in.state) + " is none of the driver's codes 0..9";
    return false;
  }
  const std::pair<const char*, float> fields[] = {
      {"batteryPercent", in.battery_percent}, {"rotX", in.rot_x_deg}, {"rotY", in.rot_y_deg},
      {"rotZ", in.rot_z_deg}, {"vx", in.vx_mm_s}, {"vy", in.vy_mm_s}, {"vz", in.vz_mm_s},
      {"ax", in.ax_g}, {"ay", in.ay_g}, {"az", in.az_g}};
  for (const auto& [name, value] : fields) {
    if (!Finite(name, value, error)) return false;
  }
  if (in.altd_mm < 0) {
    *error = "navdata altd is negative (" + std::to_string(in.altd_mm) + " mm)";
    return false;
  }
  if (in.battery_percent < 0.0f || in.battery_percent > 100.0f) {
    std::ostringstream s;
    s << "navdata batteryPercent " << in.battery_percent << " is outside 0-100";
    *error = s.str();
    return false;
  }
  const double speed = std::sqrt(double(in.vx_mm_s) * in.vx_mm_s + double(in.vy_mm_s) * in.vy_mm_s +
                                 double(in.vz_mm_s) * in.vz_mm_s) / 1000.0;
  if (speed > options.max_speed_m_s) {
    std::ostringstream s;
    s << "navdata speed " << speed << " m/s exceeds " << options.max_speed_m_s << " m/s";
    *error = s.str();
    return false;
  }
  StackNavdata o;
  o.state = static_cast<uint8_t>(in.state);
  o.battery_percent = in.battery_percent;
  o.rot_x_deg = in.rot_x_deg;
  o.rot_y_deg = in.rot_y_deg;
  o.rot_z_deg = in.rot_z_deg;
  o.altd_mm = in.altd_mm;
  o.vx_mm_s = in.vx_mm_s;
  o.vy_mm_s = in.vy_mm_s;
  o.vz_mm_s = in.vz_mm_s;
  o.ax_g = in.ax_g;
  o.ay_g = in.ay_g;
  o.az_g = in.az_g;
  // altd is a vertical altitude; the stack's altimeter (sensor_msgs/Range) is the ultrasound's
  // range along the body's down axis: h / (cos roll cos pitch).
  constexpr double kRad = M_PI / 180.0;
  const double cos_tilt = std::cos(in.rot_x_deg * kRad) * std::cos(in.rot_y_deg * kRad);
  if (!(cos_tilt > 0.5)) {  // beyond 60 deg of tilt the ultrasound sees no floor
    std::ostringstream s;
    s << "navdata tilt (rotX " << in.rot_x_deg << ", rotY " << in.rot_y_deg << " deg) leaves no altitude";
    *error = s.str();
    return false;
  }
  const double altitude = in.altd_mm / 1000.0 / cos_tilt;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  o.altitude_m = altitude < options.min_altitude_m ? -kInf : altitude > options.max_altitude_m ? kInf : altitude;
  *out = o;
  return true;
}

bool InFlight(uint32_t driver_state) {
  switch (static_cast<DriverState>(driver_state)) {
    case DriverState::kUnknown:
    case DriverState::kInited:
    case DriverState::kLanded: return false;
    default: return true;  // flying, hovering, ..., and any code the driver never sends
  }
}

}  // namespace imav::driver
