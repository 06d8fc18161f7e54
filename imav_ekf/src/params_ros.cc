#include "imav_ekf/ros/params_ros.h"

#include <algorithm>

namespace imav::ekf {
namespace {

// A fixed-size mask read as a list of booleans.
template <size_t N>
void GetMask(ParamReader* r, const char* name, std::array<bool, N>* mask, std::string* errors) {
  std::vector<bool> list(mask->begin(), mask->end());
  if (!r->Get(name, &list)) return;
  if (list.size() != N) {
    *errors += std::string("~") + name + " must list " + std::to_string(N) + " booleans, got " +
               std::to_string(list.size()) + "; ";
    return;
  }
  std::copy(list.begin(), list.end(), mask->begin());
}

}  // namespace

std::string ReadFilterParams(ParamReader* r, FilterParams* p) {
  std::string errors;
  r->Get("gravity", &p->gravity);
  r->Get("history_length", &p->history_length);
  r->Get("max_pending", &p->max_pending);
  r->Get("gyro_noise_density", &p->imu.gyro_noise_density);
  r->Get("gyro_bias_random_walk", &p->imu.gyro_bias_random_walk);
  r->Get("accel_noise_density", &p->imu.accel_noise_density);
  r->Get("accel_bias_random_walk", &p->imu.accel_bias_random_walk);
  r->Get("imu_adaptive", &p->imu.adaptive);
  r->Get("imu_adapt_time", &p->imu.adapt_time);
  r->Get("imu_min_scale", &p->imu.min_scale);
  r->Get("imu_max_scale", &p->imu.max_scale);
  r->Get("imu_spike_gyro", &p->imu.spike_gyro);
  r->Get("imu_spike_accel", &p->imu.spike_accel);
  r->Get("imu_spike_run", &p->imu.spike_run);
  r->Get("init_at_rest_window", &p->init.at_rest_window);
  r->Get("init_at_rest_accel_tolerance", &p->init.at_rest_accel_tolerance);
  r->Get("init_at_rest_gyro_max", &p->init.at_rest_gyro_max);
  r->Get("init_at_rest_velocity_max", &p->init.at_rest_velocity_max);
  r->Get("init_tilt_sigma", &p->init.tilt_sigma);
  r->Get("init_velocity_sigma_at_rest", &p->init.velocity_sigma_at_rest);
  r->Get("init_velocity_sigma_moving", &p->init.velocity_sigma_moving);
  r->Get("init_gyro_bias_sigma", &p->init.gyro_bias_sigma);
  r->Get("init_accel_bias_sigma", &p->init.accel_bias_sigma);
  r->Get("fuse_pose", &p->pose.enabled);
  GetMask(r, "pose_mask", &p->pose.mask, &errors);
  r->Get("pose_position_sigma_floor", &p->pose.position_sigma_floor);
  r->Get("pose_orientation_sigma_floor", &p->pose.orientation_sigma_floor);
  r->Get("pose_gate", &p->pose.gate);
  r->Get("fuse_altitude", &p->altitude.enabled);
  r->Get("altitude_sigma", &p->altitude.sigma);
  r->Get("altitude_min_range", &p->altitude.min_range);
  r->Get("altitude_max_range", &p->altitude.max_range);
  r->Get("altitude_max_tilt", &p->altitude.max_tilt);
  r->Get("altitude_gate", &p->altitude.gate);
  r->Get("fuse_velocity", &p->velocity.enabled);
  GetMask(r, "velocity_mask", &p->velocity.mask, &errors);
  r->Get("velocity_sigma", &p->velocity.sigma);
  r->Get("velocity_gate", &p->velocity.gate);
  r->Get("velocity_bias_random_walk", &p->velocity.bias_random_walk);
  r->Get("init_velocity_bias_sigma", &p->velocity.bias_sigma);
  r->Get("lost_after_pose_rejections", &p->health.lost_after_pose_rejections);
  r->Get("lost_position_sigma", &p->health.lost_position_sigma);
  r->Get("time_jump_reset", &p->health.time_jump_reset);
  r->Get("max_imu_step", &p->health.max_imu_step);
  r->Get("imu_delay", &p->delays.imu);
  r->Get("pose_delay", &p->delays.pose);
  r->Get("pose_time_sigma", &p->pose.time_sigma);
  r->Get("pose_position_sigma_correlated", &p->pose.position_sigma_correlated);
  r->Get("pose_position_sigma_correlated_per_m", &p->pose.position_sigma_correlated_per_m);
  r->Get("pose_orientation_sigma_correlated", &p->pose.orientation_sigma_correlated);
  r->Get("pose_correlation_time", &p->pose.correlation_time);
  r->Get("pose_gap_s", &p->pose.gap_s);
  r->Get("pose_gap_distrust_s", &p->pose.gap_distrust_s);
  r->Get("velocity_delay", &p->delays.velocity);
  r->Get("altitude_delay", &p->delays.altitude);
  return errors + Validate(*p);
}

}  // namespace imav::ekf
