#include "imav_ekf/params.h"

#include <cmath>
#include <sstream>

namespace imav::ekf {
namespace {

// Appends "name = value must be ..." to out when ok is false.
void Require(std::ostringstream& out, bool ok, const char* name, double value, const char* rule) {
  if (!ok) out << (out.tellp() > 0 ? "; " : "") << name << " = " << value << " must be " << rule;
}

bool Positive(double v) { return std::isfinite(v) && v > 0.0; }
bool NonNegative(double v) { return std::isfinite(v) && v >= 0.0; }

}  // namespace

double ChiSquare99(int dof) {
  static constexpr double kTable[] = {6.635, 9.210, 11.345, 13.277, 15.086, 16.812};
  return kTable[std::min(std::max(dof, 1), 6) - 1];
}

std::string Validate(const FilterParams& p) {
  std::ostringstream e;
  Require(e, Positive(p.gravity), "gravity", p.gravity, "> 0");
  Require(e, Positive(p.history_length), "history_length", p.history_length, "> 0");
  Require(e, p.max_pending > 0, "max_pending", p.max_pending, "> 0");
  Require(e, Positive(p.imu.gyro_noise_density), "gyro_noise_density", p.imu.gyro_noise_density, "> 0");
  Require(e, Positive(p.imu.gyro_bias_random_walk), "gyro_bias_random_walk", p.imu.gyro_bias_random_walk, "> 0");
  Require(e, Positive(p.imu.accel_noise_density), "accel_noise_density", p.imu.accel_noise_density, "> 0");
  Require(e, Positive(p.imu.accel_bias_random_walk), "accel_bias_random_walk", p.imu.accel_bias_random_walk, "> 0");
  Require(e, Positive(p.init.at_rest_window), "init_at_rest_window", p.init.at_rest_window, "> 0");
  Require(e, Positive(p.init.at_rest_accel_tolerance), "init_at_rest_accel_tolerance",
          p.init.at_rest_accel_tolerance, "> 0");
  Require(e, Positive(p.init.at_rest_gyro_max), "init_at_rest_gyro_max", p.init.at_rest_gyro_max, "> 0");
  Require(e, Positive(p.init.at_rest_velocity_max), "init_at_rest_velocity_max", p.init.at_rest_velocity_max, "> 0");
  Require(e, Positive(p.init.tilt_sigma), "init_tilt_sigma", p.init.tilt_sigma, "> 0");
  Require(e, Positive(p.init.velocity_sigma_at_rest), "init_velocity_sigma_at_rest", p.init.velocity_sigma_at_rest,
          "> 0");
  Require(e, Positive(p.init.velocity_sigma_moving), "init_velocity_sigma_moving", p.init.velocity_sigma_moving,
          "> 0");
  Require(e, Positive(p.init.gyro_bias_sigma), "init_gyro_bias_sigma", p.init.gyro_bias_sigma, "> 0");
  Require(e, Positive(p.init.accel_bias_sigma), "init_accel_bias_sigma", p.init.accel_bias_sigma, "> 0");
  Require(e, Positive(p.pose.position_sigma_floor), "pose_position_sigma_floor", p.pose.position_sigma_floor, "> 0");
  Require(e, Positive(p.pose.orientation_sigma_floor), "pose_orientation_sigma_floor",
          p.pose.orientation_sigma_floor, "> 0");
  Require(e, std::isfinite(p.pose.gate), "pose_gate", p.pose.gate, "finite");
  Require(e, Positive(p.altitude.sigma), "altitude_sigma", p.altitude.sigma, "> 0");
  Require(e, NonNegative(p.altitude.min_range), "altitude_min_range", p.altitude.min_range, ">= 0");
  Require(e, std::isfinite(p.altitude.max_range) && p.altitude.max_range > p.altitude.min_range,
          "altitude_max_range", p.altitude.max_range, "> altitude_min_range");
  Require(e, Positive(p.altitude.max_tilt) && p.altitude.max_tilt < 1.5, "altitude_max_tilt", p.altitude.max_tilt,
          "in (0, 1.5) rad");
  Require(e, std::isfinite(p.altitude.gate), "altitude_gate", p.altitude.gate, "finite");
  Require(e, Positive(p.velocity.sigma), "velocity_sigma", p.velocity.sigma, "> 0");
  Require(e, std::isfinite(p.velocity.gate), "velocity_gate", p.velocity.gate, "finite");
  Require(e, NonNegative(p.velocity.bias_random_walk), "velocity_bias_random_walk", p.velocity.bias_random_walk,
          ">= 0");
  Require(e, NonNegative(p.velocity.bias_sigma), "init_velocity_bias_sigma", p.velocity.bias_sigma, ">= 0");
  Require(e, p.health.lost_after_pose_rejections > 0, "lost_after_pose_rejections",
          p.health.lost_after_pose_rejections, "> 0");
  Require(e, Positive(p.health.lost_position_sigma), "lost_position_sigma", p.health.lost_position_sigma, "> 0");
  Require(e, Positive(p.health.time_jump_reset), "time_jump_reset", p.health.time_jump_reset, "> 0");
  Require(e, Positive(p.health.max_imu_step), "max_imu_step", p.health.max_imu_step, "> 0");
  Require(e, Positive(p.imu.adapt_time), "imu_adapt_time", p.imu.adapt_time, "> 0");
  Require(e, NonNegative(p.pose.time_sigma), "pose_time_sigma", p.pose.time_sigma, ">= 0");
  Require(e, Positive(p.pose.gap_s), "pose_gap_s", p.pose.gap_s, "> 0");
  Require(e, NonNegative(p.pose.position_sigma_correlated), "pose_position_sigma_correlated",
          p.pose.position_sigma_correlated, ">= 0");
  Require(e, NonNegative(p.pose.position_sigma_correlated_per_m), "pose_position_sigma_correlated_per_m",
          p.pose.position_sigma_correlated_per_m, ">= 0");
  Require(e, NonNegative(p.pose.orientation_sigma_correlated), "pose_orientation_sigma_correlated",
          p.pose.orientation_sigma_correlated, ">= 0");
  Require(e, Positive(p.pose.correlation_time), "pose_correlation_time", p.pose.correlation_time, "> 0");
  Require(e, NonNegative(p.pose.gap_distrust_s), "pose_gap_distrust_s", p.pose.gap_distrust_s, ">= 0");
  Require(e, Positive(p.imu.min_scale) && p.imu.min_scale <= 1.0, "imu_min_scale", p.imu.min_scale, "in (0, 1]");
  Require(e, std::isfinite(p.imu.max_scale) && p.imu.max_scale >= 1.0, "imu_max_scale", p.imu.max_scale, ">= 1");
  Require(e, Positive(p.imu.spike_gyro), "imu_spike_gyro", p.imu.spike_gyro, "> 0");
  Require(e, Positive(p.imu.spike_accel), "imu_spike_accel", p.imu.spike_accel, "> 0");
  Require(e, p.imu.spike_run >= 1, "imu_spike_run", p.imu.spike_run, ">= 1");
  const double delays[] = {p.delays.imu, p.delays.pose, p.delays.velocity, p.delays.altitude};
  const char* names[] = {"imu_delay", "pose_delay", "velocity_delay", "altitude_delay"};
  for (int i = 0; i < 4; ++i) {
    Require(e, delays[i] >= 0.0 && delays[i] < 1.0, names[i], delays[i], "in [0, 1) s");
  }
  // A measurement must still find its moment in the history: its delay beyond the IMU's.
  Require(e, p.delays.pose - p.delays.imu < p.history_length, "pose_delay", p.delays.pose,
          "< imu_delay + history_length (a later pose would always be older than the history)");
  bool any_pose_axis = false;
  for (bool b : p.pose.mask) any_pose_axis |= b;
  Require(e, !p.pose.enabled || any_pose_axis, "pose_mask (axes on)", 0, "at least one axis when the pose is fused");
  bool any_velocity_axis = false;
  for (bool b : p.velocity.mask) any_velocity_axis |= b;
  Require(e, !p.velocity.enabled || any_velocity_axis, "velocity_mask (axes on)", 0,
          "at least one axis when the velocity is fused");
  return e.str();
}

}  // namespace imav::ekf
