// Position controller: the pose estimate and a target in, AR.Drone cmd_vel fractions out.
//
// Cascade (world frame, ENU): position error -> velocity set-point (P, plus the target's
// feed-forward velocity, saturated, its rate of change limited so the drone accelerates gently: an
// abrupt full tilt blurs the camera's view and outruns the estimator) -> horizontal acceleration (PI on the velocity error, plus a
// drag feed-forward, conditional-integration anti-windup) -> tilt, rotated by the yaw into the
// body frame. Vertical: P on altitude -> vertical speed; yaw: P on the wrapped yaw error -> yaw
// rate. Each command is then a fraction of the drone's limit, as the real driver takes it:
//   linear.x / linear.y = pitch / roll as a fraction of max_tilt, body forward / left;
//   linear.z = fraction of max_vz; angular.z = fraction of max_yaw_rate; all clamped to [-1, 1].
#pragma once

#include <Eigen/Core>
#include <string>

namespace imav::mission {

struct ControllerGains {
  double kp_pos_xy = 0.9;        // 1/s: position error -> velocity set-point
  double kp_vel_xy = 1.8;        // 1/s: velocity error -> acceleration
  double ki_vel_xy = 0.3;        // 1/s^2: integral of the velocity error -> acceleration
  double integral_limit = 0.5;   // m/s^2: the most acceleration the integral may hold
  double drag_ff = 1.0;          // 1/s: acceleration that sustains a velocity against drag
  double max_speed_xy = 0.8;     // m/s: horizontal speed set-point limit
  double max_accel_xy = 0.6;     // m/s^2: how fast the horizontal velocity set-point may change
  double kp_z = 1.2;             // 1/s: altitude error -> vertical speed
  double max_speed_z = 0.5;      // m/s
  double kp_yaw = 1.5;           // 1/s: yaw error -> yaw rate
  double max_yaw_rate = 0.8;     // rad/s
};

// The drone's command limits (SDK indoor defaults; the simulator uses the same).
struct DroneLimits {
  double max_tilt = 12.0 * 3.14159265358979323846 / 180.0;       // rad
  double max_vz = 0.7;                                           // m/s
  double max_yaw_rate = 100.0 * 3.14159265358979323846 / 180.0;  // rad/s
  double gravity = 9.80665;                                      // m/s^2
};

struct Target {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // world
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // world, feed-forward
  double yaw = 0.0;                                     // rad, world
  double max_speed_xy = -1.0;                           // m/s; < 0: the gains' limit
};

struct State {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // world
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // world
  double yaw = 0.0;                                     // rad, world
};

// The four cmd_vel components, fractions in [-1, 1].
struct Command {
  double forward = 0.0;  // linear.x: pitch fraction (body forward)
  double left = 0.0;     // linear.y: roll fraction (body left)
  double up = 0.0;       // linear.z: vertical speed fraction
  double yaw_rate = 0.0; // angular.z: yaw rate fraction (counter-clockwise)
};

double WrapAngle(double a);  // to (-pi, pi]

class PositionController {
 public:
  PositionController(const ControllerGains& gains, const DroneLimits& limits);
  // One control period of dt seconds (dt > 0); resets the integral on a dt it cannot trust.
  Command Update(const State& state, const Target& target, double dt);
  void Reset();  // forget the integral (a new leg, or the controller was not in charge)
  const Eigen::Vector2d& Integral() const { return integral_; }

 private:
  ControllerGains gains_;
  DroneLimits limits_;
  Eigen::Vector2d integral_ = Eigen::Vector2d::Zero();  // m/s^2, world x/y
  Eigen::Vector2d velocity_sp_ = Eigen::Vector2d::Zero();  // m/s, world x/y, the last set-point
  bool have_velocity_sp_ = false;  // false after Reset: start from the measured velocity
};

// Checks gains and limits; returns an empty string or what is wrong.
std::string ValidateGains(const ControllerGains& gains);
std::string ValidateLimits(const DroneLimits& limits);

}  // namespace imav::mission
