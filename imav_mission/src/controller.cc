#include "imav_mission/controller.h"

#include <algorithm>
#include <cmath>

namespace imav::mission {
namespace {

constexpr double kPi = 3.14159265358979323846;

double Clamp(double v, double limit) { return std::clamp(v, -limit, limit); }

Eigen::Vector2d ClampNorm(const Eigen::Vector2d& v, double limit) {
  const double n = v.norm();
  return n > limit ? Eigen::Vector2d(v * (limit / n)) : v;
}

bool Finite(const Eigen::Vector3d& v) { return v.allFinite(); }

}  // namespace

double WrapAngle(double a) {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a <= 0.0) a += 2.0 * kPi;
  return a - kPi;
}

std::string ValidateGains(const ControllerGains& g) {
  const double gains[] = {g.kp_pos_xy, g.kp_vel_xy, g.ki_vel_xy, g.integral_limit, g.drag_ff, g.max_speed_xy,
                          g.max_accel_xy, g.kp_z, g.max_speed_z, g.kp_yaw, g.max_yaw_rate};
  for (double v : gains) {
    if (!std::isfinite(v) || v < 0.0) return "controller gains and limits must be finite and >= 0";
  }
  if (g.kp_pos_xy <= 0.0 || g.kp_vel_xy <= 0.0 || g.kp_z <= 0.0 || g.kp_yaw <= 0.0) {
    return "controller: kp_pos_xy, kp_vel_xy, kp_z and kp_yaw must be > 0";
  }
  if (g.max_speed_xy <= 0.0 || g.max_accel_xy <= 0.0 || g.max_speed_z <= 0.0 || g.max_yaw_rate <= 0.0) {
    return "controller: max_speed_xy, max_accel_xy, max_speed_z and max_yaw_rate must be > 0";
  }
  return "";
}

std::string ValidateLimits(const DroneLimits& l) {
  if (!(l.max_tilt > 0.0 && l.max_tilt < kPi / 2)) return "drone: max_tilt must be in (0, 90) deg";
  if (!(l.max_vz > 0.0 && std::isfinite(l.max_vz))) return "drone: max_vz must be > 0";
  if (!(l.max_yaw_rate > 0.0 && std::isfinite(l.max_yaw_rate))) return "drone: max_yaw_rate must be > 0";
  if (!(l.gravity > 0.0 && std::isfinite(l.gravity))) return "drone: gravity must be > 0";
  return "";
}

PositionController::PositionController(const ControllerGains& gains, const DroneLimits& limits)
    : gains_(gains), limits_(limits) {}

void PositionController::Reset() {
  integral_.setZero();
  have_velocity_sp_ = false;
}

Command PositionController::Update(const State& state, const Target& target, double dt) {
  Command cmd;
  if (!(dt > 0.0 && dt < 1.0) || !Finite(state.position) || !Finite(state.velocity) || !std::isfinite(state.yaw) ||
      !Finite(target.position) || !Finite(target.velocity) || !std::isfinite(target.yaw)) {
    Reset();
    return cmd;  // all zeros: the drone's own hover
  }
  const double max_speed =
      target.max_speed_xy > 0.0 ? std::min(target.max_speed_xy, gains_.max_speed_xy) : gains_.max_speed_xy;

  // Outer loop: position -> velocity set-point.
  const Eigen::Vector2d position_error = (target.position - state.position).head<2>();
  const Eigen::Vector2d wanted =
      ClampNorm(target.velocity.head<2>() + gains_.kp_pos_xy * position_error, max_speed);
  if (!have_velocity_sp_) velocity_sp_ = state.velocity.head<2>();
  have_velocity_sp_ = true;
  velocity_sp_ += ClampNorm(wanted - velocity_sp_, gains_.max_accel_xy * dt);
  const Eigen::Vector2d velocity_sp = velocity_sp_;

  // Inner loop: velocity -> acceleration -> tilt in the body frame.
  const Eigen::Vector2d velocity_error = velocity_sp - state.velocity.head<2>();
  const Eigen::Vector2d accel_world =
      gains_.kp_vel_xy * velocity_error + integral_ + gains_.drag_ff * velocity_sp;
  const double c = std::cos(state.yaw), s = std::sin(state.yaw);
  const Eigen::Vector2d accel_body(c * accel_world.x() + s * accel_world.y(),
                                   -s * accel_world.x() + c * accel_world.y());
  Eigen::Vector2d tilt_fraction(std::atan(accel_body.x() / limits_.gravity) / limits_.max_tilt,
                                std::atan(accel_body.y() / limits_.gravity) / limits_.max_tilt);
  const double largest = tilt_fraction.cwiseAbs().maxCoeff();
  const bool saturated = largest > 1.0;
  if (saturated) tilt_fraction /= largest;  // keep the direction of the acceleration

  // Anti-windup: integrate only while the output can still follow.
  if (!saturated) {
    integral_ = ClampNorm(integral_ + gains_.ki_vel_xy * velocity_error * dt, gains_.integral_limit);
  }

  const double vz_sp = Clamp(target.velocity.z() + gains_.kp_z * (target.position.z() - state.position.z()),
                             gains_.max_speed_z);
  const double yaw_rate_sp = Clamp(gains_.kp_yaw * WrapAngle(target.yaw - state.yaw), gains_.max_yaw_rate);

  cmd.forward = tilt_fraction.x();
  cmd.left = tilt_fraction.y();
  cmd.up = Clamp(vz_sp / limits_.max_vz, 1.0);
  cmd.yaw_rate = Clamp(yaw_rate_sp / limits_.max_yaw_rate, 1.0);
  return cmd;
}

}  // namespace imav::mission
