// Synthetic flights for the filter's tests: a smooth 3D trajectory with analytic derivatives, and
// sensors with the simulator's noise model (white noise from the densities, random-walk biases).
#pragma once

#include <functional>
#include <random>
#include <vector>

#include "imav_ekf/filter.h"

namespace imav::ekf::test {

struct Truth {
  double t = 0.0;
  NominalState x;                                   // p, v, q and the biases at t
  Eigen::Vector3d omega_body = Eigen::Vector3d::Zero();  // true angular velocity
  Eigen::Vector3d force_body = Eigen::Vector3d::Zero();  // true specific force
};

// p = c + A sin(w t + phase) per axis; ZYX Euler angles likewise; gravity 9.81.
Truth TrajectoryAt(double t, double gravity = 9.81);

// The error of an estimate against the truth: dp, dv (world), dtheta (body, true = q Exp(dtheta)).
Eigen::Matrix<double, 9, 1> Error9(const NominalState& estimate, const NominalState& truth);

struct SensorConfig {
  double imu_rate = 200.0;
  double pose_rate = 30.0;
  double pose_delay_min = 0.05;
  double pose_delay_max = 0.10;
  double pose_position_sigma = 0.05;
  double pose_orientation_sigma = 0.02;
  // An error the poses' positions share from frame to frame (a calibration's): a first-order
  // Gauss-Markov offset of this stationary sigma and correlation time, from its own random stream,
  // not in the poses' covariance; the filter is told both (MatchingParams).
  double pose_position_correlated_sigma = 0.0;  // m, per axis
  double pose_correlation_time = 1.0;           // s
  double pose_range = 0.0;                      // m, each pose's range (PoseMeasurement::range)
  double altitude_rate = 25.0;   // 0 disables
  double altitude_sigma = 0.03;
  double velocity_rate = 15.0;   // 0 disables
  double velocity_delay = 0.075;
  double velocity_sigma = 0.1;
  // The velocity's bias: a random walk from velocity_bias0 (its own random stream, so that runs
  // without one draw as before); the filter is told velocity_bias_sigma as its prior.
  Eigen::Vector3d velocity_bias0 = Eigen::Vector3d::Zero();
  double velocity_bias_random_walk = 0.0;  // m/s/sqrt(s)
  double velocity_bias_sigma = 0.02;       // m/s
  Eigen::Vector3d gyro_bias0 = Eigen::Vector3d(0.004, -0.003, 0.002);
  Eigen::Vector3d accel_bias0 = Eigen::Vector3d(0.05, -0.04, 0.06);
  // The IMU's true white-noise densities as a multiple of the filter's assumption (a unit noisier
  // or quieter than the datasheet says).
  double imu_noise_scale = 1.0;
  double no_pose_from = -1.0;    // poses stamped in [no_pose_from, no_pose_to) are not seen
  double no_pose_to = -1.0;
};

// One event of a run, in the order it reaches the filter.
struct Event {
  double arrival = 0.0;
  enum Kind { kImu, kPose, kAltitude, kVelocity } kind = kImu;
  ImuSample imu;
  PoseMeasurement pose;
  AltitudeMeasurement altitude;
  VelocityMeasurement velocity;
};

struct Run {
  std::vector<Event> events;   // sorted by arrival (IMU first at equal arrival)
  std::vector<Truth> truth;    // one per IMU sample, same order as the IMU events
};

// A run of the given duration; every random draw comes from seed.
Run MakeRun(double duration, const SensorConfig& cfg, unsigned seed);

// Hands one event to the filter.
InputReport Feed(Ekf& ekf, const Event& e);

// Feeds every event of the run; after each IMU event calls after_imu(truth at that sample, ekf).
void Drive(Ekf& ekf, const Run& run, const std::function<void(const Truth&, const Ekf&)>& after_imu);

// Parameters matching SensorConfig's noise (the pose covariance comes with each pose).
FilterParams MatchingParams(const SensorConfig& cfg);

// Wilson-Hilferty approximation of the chi-square quantile (p in (0, 1), k degrees of freedom).
double ChiSquareQuantile(double p, double k);

}  // namespace imav::ekf::test
