#include "imav_sim/firmware.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <sstream>

namespace imav::sim {
namespace {

Eigen::Matrix3d Rpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// Euler-angle rates (roll, pitch, yaw; Z-Y-X) to body angular velocity.
Eigen::Vector3d EulerRatesToBody(double roll, double pitch, const Eigen::Vector3d& rates) {
  const double sr = std::sin(roll), cr = std::cos(roll), sp = std::sin(pitch), cp = std::cos(pitch);
  return {rates.x() - rates.z() * sp, rates.y() * cr + rates.z() * sr * cp, -rates.y() * sr + rates.z() * cr * cp};
}

Eigen::Vector3d Vee(const Eigen::Matrix3d& m) { return {m(2, 1), m(0, 2), m(1, 0)}; }

}  // namespace

bool SanitiseCommand(const VelocityCommand& in, VelocityCommand* out, std::string* warning) {
  const double* v[6] = {&in.linear_x, &in.linear_y, &in.linear_z, &in.angular_x, &in.angular_y, &in.angular_z};
  const char* names[6] = {"linear.x", "linear.y", "linear.z", "angular.x", "angular.y", "angular.z"};
  std::ostringstream bad, clamped;
  for (int i = 0; i < 6; ++i) {
    if (!std::isfinite(*v[i])) bad << " " << names[i] << "=" << *v[i];
    else if (std::abs(*v[i]) > 1.0) clamped << " " << names[i] << "=" << *v[i];
  }
  if (!bad.str().empty()) {
    if (warning) *warning = "cmd_vel refused (not finite:" + bad.str() + "); keeping the previous command";
    return false;
  }
  VelocityCommand c = in;
  double* w[6] = {&c.linear_x, &c.linear_y, &c.linear_z, &c.angular_x, &c.angular_y, &c.angular_z};
  for (double* x : w) *x = std::clamp(*x, -1.0, 1.0);
  *out = c;
  if (warning) {
    warning->clear();
    if (!clamped.str().empty()) *warning = "cmd_vel components are fractions in [-1, 1]; clamped" + clamped.str();
  }
  return true;
}

Firmware::Firmware(const FirmwareParams& params, const AirframeParams& airframe, const Eigen::Vector3d& inertia)
    : params_(params),
      airframe_(airframe),
      inertia_(inertia),
      roll_(params.roll_tau),
      pitch_(params.pitch_tau),
      yaw_rate_(params.yaw_rate_wn, params.yaw_rate_zeta),
      vz_(params.vz_wn, params.vz_zeta) {}

void Firmware::ResetReferences(const BodyState& s) {
  roll_.Reset(0.0);
  pitch_.Reset(0.0);
  yaw_rate_.Reset(0.0);
  vz_.Reset(0.0);
  yaw_ref_ = RollPitchYaw(s.orientation.toRotationMatrix()).z();
  z_ref_ = s.position.z();
}

RequestResult Firmware::Takeoff(const BodyState& now) {
  switch (state_) {
    case FlightState::kLanded:
      ResetReferences(now);
      command_ = VelocityCommand();
      state_ = FlightState::kTakingOff;
      return {true, "taking off"};
    case FlightState::kCrashed:
      return {false, "takeoff ignored: the drone has crashed; send ardrone/reset first"};
    default:
      return {false, std::string("takeoff ignored: the drone is already in the air (") + FlightStateName(state_) + ")"};
  }
}

RequestResult Firmware::Land() {
  switch (state_) {
    case FlightState::kTakingOff:
    case FlightState::kHovering:
    case FlightState::kFlying:
      state_ = FlightState::kLanding;
      return {true, "landing"};
    case FlightState::kLanding:
      return {false, "land ignored: already landing"};
    case FlightState::kLanded:
      return {false, "land ignored: the drone is on the ground (LANDED)"};
    case FlightState::kCrashed:
      return {false, "land ignored: the drone has crashed; send ardrone/reset"};
  }
  return {false, "land ignored"};
}

RequestResult Firmware::Reset(bool* upright) {
  *upright = false;
  if (state_ == FlightState::kCrashed) {
    state_ = FlightState::kLanded;
    *upright = true;
    return {true, "reset: CRASHED -> LANDED, set upright on the ground where it lay"};
  }
  if (IsAirborne(state_)) {
    state_ = FlightState::kCrashed;
    return {true, std::string("reset in the air (") + FlightStateName(FlightState::kCrashed) +
                      "): emergency motor stop, as on the real drone"};
  }
  return {false, "reset ignored: the drone is landed and not in emergency"};
}

Eigen::Vector2d Firmware::HoverTilt(const BodyState& s, const Eigen::Vector3d& velocity_estimate_body) const {
  // Velocity hold in the heading frame: the tilt that decelerates at hover_velocity_gain * v.
  const double yaw = RollPitchYaw(s.orientation.toRotationMatrix()).z();
  const Eigen::Vector3d v_world = s.orientation * velocity_estimate_body;
  const Eigen::Vector2d v_heading = Eigen::Rotation2Dd(-yaw) * v_world.head<2>();
  const Eigen::Vector2d accel = -params_.hover_velocity_gain * v_heading;
  const double g = airframe_.gravity;
  const double pitch = std::clamp(std::atan(accel.x() / g), -params_.max_tilt, params_.max_tilt);
  const double roll = std::clamp(-std::atan(accel.y() / g), -params_.max_tilt, params_.max_tilt);
  return {roll, pitch};
}

Wrench Firmware::Control(const BodyState& s, const Eigen::Vector3d& velocity_estimate_body, double dt) {
  if (state_ == FlightState::kLanded || state_ == FlightState::kCrashed) {
    ResetReferences(s);
    return {};
  }
  // Set-points of the identified models for this state.
  double roll_cmd = 0, pitch_cmd = 0, yaw_rate_cmd = 0, vz_cmd = 0;
  const bool commanded = state_ == FlightState::kHovering || state_ == FlightState::kFlying;
  if (commanded) state_ = command_.AutoHover() ? FlightState::kHovering : FlightState::kFlying;
  if (state_ == FlightState::kFlying) {
    pitch_cmd = command_.linear_x * params_.max_tilt;
    roll_cmd = -command_.linear_y * params_.max_tilt;
    yaw_rate_cmd = command_.angular_z * params_.max_yaw_rate;
    vz_cmd = command_.linear_z * params_.max_vertical_speed;
    if ((z_ref_ >= params_.altitude_max && vz_cmd > 0) || (z_ref_ <= params_.altitude_min && vz_cmd < 0)) vz_cmd = 0;
  } else {
    const Eigen::Vector2d tilt = HoverTilt(s, velocity_estimate_body);
    roll_cmd = tilt.x();
    pitch_cmd = tilt.y();
    if (state_ == FlightState::kTakingOff) {
      // Climb, slowing down over the last 0.25 m.
      vz_cmd = std::clamp(4.0 * (params_.takeoff_altitude - z_ref_), 0.0, params_.takeoff_speed);
    } else if (state_ == FlightState::kLanding) {
      vz_cmd = -params_.landing_speed;
    }
  }
  roll_.Step(roll_cmd, dt);
  pitch_.Step(pitch_cmd, dt);
  yaw_rate_.Step(yaw_rate_cmd, dt);
  vz_.Step(vz_cmd, dt);
  yaw_ref_ = std::remainder(yaw_ref_ + yaw_rate_.Value() * dt, 2 * M_PI);
  z_ref_ += vz_.Value() * dt;

  // Attitude: a body-rate loop of time constant rate_loop_tau under a critically damped angle loop,
  // with the references' rates and accelerations fed forward.
  const Eigen::Matrix3d r = s.orientation.toRotationMatrix();
  const Eigen::Matrix3d r_ref = Rpy(roll_.Value(), pitch_.Value(), yaw_ref_);
  const Eigen::Vector3d w_ref = EulerRatesToBody(roll_.Value(), pitch_.Value(),
                                                 {roll_.Rate(), pitch_.Rate(), yaw_rate_.Value()});
  const Eigen::Vector3d a_ref = EulerRatesToBody(roll_.Value(), pitch_.Value(),
                                                 {roll_.Accel(), pitch_.Accel(), yaw_rate_.Rate()});
  const Eigen::Vector3d e_r = 0.5 * Vee(r_ref.transpose() * r - r.transpose() * r_ref);
  const Eigen::Matrix3d r_err = r.transpose() * r_ref;
  const double k_att = 1.0 / (4.0 * params_.rate_loop_tau);
  const Eigen::Vector3d w_cmd = r_err * w_ref - k_att * e_r;
  const Eigen::Vector3d alpha = r_err * a_ref + (w_cmd - s.angular_velocity) / params_.rate_loop_tau;
  const Eigen::Vector3d iw = inertia_.cwiseProduct(s.angular_velocity);
  Wrench out;
  out.torque_body = inertia_.cwiseProduct(alpha) + s.angular_velocity.cross(iw);

  // Vertical: the same structure on altitude and vertical speed; thrust tilted by the attitude.
  const double k_z = 1.0 / (4.0 * params_.vertical_loop_tau);
  const double vz_target = vz_.Value() + k_z * (z_ref_ - s.position.z());
  const double az = vz_.Rate() + (vz_target - s.velocity.z()) / params_.vertical_loop_tau;
  const double m = airframe_.mass, g = airframe_.gravity;
  out.thrust = std::clamp(m * (g + az) / std::max(r(2, 2), 0.5), 0.0, airframe_.max_thrust_to_weight * m * g);
  return out;
}

void Firmware::AfterStep(const BodyState& s, bool touching_ground) {
  if (!IsAirborne(state_)) return;
  const Eigen::Vector3d up = s.orientation * Eigen::Vector3d::UnitZ();
  if (std::acos(std::clamp(up.z(), -1.0, 1.0)) > params_.flip_angle) {
    state_ = FlightState::kCrashed;
    return;
  }
  if (state_ == FlightState::kTakingOff && std::abs(params_.takeoff_altitude - s.position.z()) < 0.05 &&
      std::abs(s.velocity.z()) < 0.1) {
    state_ = FlightState::kHovering;
    command_ = VelocityCommand();
  }
  if (state_ == FlightState::kLanding && touching_ground && z_ref_ < s.position.z()) {
    state_ = FlightState::kLanded;  // the skids are down and the reference is below: motors off
  }
}

}  // namespace imav::sim
