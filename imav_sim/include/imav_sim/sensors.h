// The drone's sensors: each with its rate, noise and bias as parameters. Defaults: the ADIS16448
// IMU model RotorS uses, the AR.Drone's ultrasound and navdata (docs/background/ardrone.md).
//
// Noise densities are continuous-time: a sample at rate f has white noise sigma = density sqrt(f);
// a bias random walk grows by rw sqrt(dt) per dt.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

#include <random>
#include <vector>

#include "imav_common/arena.h"
#include "imav_sim/body_state.h"
#include "imav_sim/flight_state.h"
#include "imav_sim/random.h"

namespace imav::sim {

struct ImuParams {
  double rate = 200.0;                        // Hz: the samples the driver delivers
  double internal_rate = 0.0;                 // Hz: the sensor's own (0: `rate`); a sample read at a
                                              // lower rate carries the noise of the internal one
  double gyro_noise_density = 3.39e-4;        // rad/s/sqrt(Hz)
  double gyro_bias_random_walk = 3.88e-5;     // rad/s^2/sqrt(Hz)
  double gyro_turn_on_bias_sigma = 0.0087;    // rad/s (RotorS ADIS16448)
  double accel_noise_density = 4.0e-3;        // m/s^2/sqrt(Hz)
  double accel_bias_random_walk = 6.0e-3;     // m/s^3/sqrt(Hz)
  double accel_turn_on_bias_sigma = 0.196;    // m/s^2 (RotorS ADIS16448)
  // Each unit differs: its noise densities, bias walks and turn-on biases are drawn from the seed
  // in [1 - unit_spread, 1 + unit_spread] times the figures above (0: every unit as above).
  double unit_spread = 0.0;
  // Rotor vibration while the motors turn: one sinusoid per axis at the blade-passing frequency
  // (drawn per unit in vibration_frequency x [0.9, 1.1], phases random), of these amplitudes
  // (x [1 - unit_spread, 1 + unit_spread]); sampled at `rate`, it aliases as a real one does.
  double vibration_gyro = 0.0;                // rad/s
  double vibration_accel = 0.0;               // m/s^2
  double vibration_frequency = 110.0;         // Hz
};

struct SonarParams {
  double rate = 25.0;                         // Hz
  double min_range = 0.2;                     // m: valid range of the ultrasound
  double max_range = 3.0;
  double noise_sigma = 0.01;                  // m
  double field_of_view = 0.35;                // rad, for sensor_msgs/Range
  // Over an edge (the cone's footprint, of radius range * tan(field_of_view / 2), straddles two
  // heights: a sill, a wall's top): the echo comes from either surface, and is lost with this
  // probability. With solids (not only the floor) under the drone, it measures to them.
  bool solids = false;                        // false: the floor only (z = 0)
  double edge_dropout = 0.0;                  // probability of no echo over an edge
};

// The firmware's own estimates, as navdata reports them (optical flow fused with the IMU).
struct NavdataParams {
  double rate = 50.0;                         // Hz
  double velocity_noise_sigma = 0.03;         // m/s, white, per sample
  double velocity_bias_random_walk = 0.005;   // m/s/sqrt(s): the optical flow's slow drift
  double attitude_noise_sigma = 0.1 * M_PI / 180;   // rad, roll and pitch, per sample
  double yaw_drift_random_walk = 0.2 * M_PI / 180;  // rad/sqrt(s): the gyro-integrated heading drifts
  double altitude_noise_sigma = 0.01;         // m
  // The optical flow's velocity error grows with height (a pixel of flow is more speed higher up):
  // the white noise and the drift are (1 + height / velocity_noise_height) times the above
  // (0: independent of height).
  double velocity_noise_height = 0.0;         // m
  double battery_drain = 100.0 / 720.0;       // percent per second in flight (about 12 min)
};

struct ImuSample {
  double stamp = 0.0;
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();     // body, rad/s
  Eigen::Vector3d linear_acceleration = Eigen::Vector3d::Zero();  // body specific force, m/s^2
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // on-board attitude estimate
  double gyro_sigma = 0.0, accel_sigma = 0.0, orientation_sigma = 0.0;  // per-sample one-sigma
};

struct SonarSample {
  double stamp = 0.0;
  double range = 0.0;  // m; -inf below min_range, +inf beyond max_range (REP-117)
};

struct NavdataSample {
  double stamp = 0.0;
  FlightState state = FlightState::kLanded;
  double battery_percent = 100.0;
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();               // rad: roll, pitch, yaw (REP-103)
  double altitude = 0.0;                                        // m, ultrasound
  Eigen::Vector3d velocity_body = Eigen::Vector3d::Zero();     // m/s
  Eigen::Vector3d specific_force_body = Eigen::Vector3d::Zero();  // m/s^2
};

// The firmware's slowly drifting estimates of body velocity and heading, advanced every physics
// step. The auto-hover flies on this velocity, so its drift moves a hovering drone as on the real one.
class OnboardEstimator {
 public:
  OnboardEstimator(const NavdataParams& params, uint64_t seed);
  void Advance(double dt, double height = 0.0);
  Eigen::Vector3d VelocityBody(const BodyState& s) const { return s.orientation.conjugate() * s.velocity + velocity_bias_; }
  // Roll and pitch true (the accelerometers keep them), yaw with the drift.
  Eigen::Vector3d Attitude(const BodyState& s) const;

 private:
  NavdataParams params_;
  Gaussian noise_;
  Eigen::Vector3d velocity_bias_ = Eigen::Vector3d::Zero();
  double yaw_bias_ = 0.0;
};

class Imu {
 public:
  Imu(const ImuParams& params, uint64_t seed);
  // `accel_world` is the body's mean acceleration since the last sample; `attitude` the on-board
  // estimate (roll, pitch, yaw) reported as the orientation, as the driver does; `motors_on` for
  // the rotors' vibration.
  ImuSample Sample(double stamp, const BodyState& s, const Eigen::Vector3d& accel_world,
                   const Eigen::Vector3d& attitude, double gravity, bool motors_on = false);
  // This unit's own figures (drawn from the seed when unit_spread > 0).
  const ImuParams& Unit() const { return unit_; }

 private:
  ImuParams params_, unit_;
  Gaussian noise_;
  Eigen::Vector3d gyro_bias_, accel_bias_;
  double vibration_frequency_ = 0.0;
  Eigen::Vector3d gyro_phase_ = Eigen::Vector3d::Zero(), accel_phase_ = Eigen::Vector3d::Zero();
};

class Sonar {
 public:
  // `solids`: what else than the floor can be under the drone (with params.solids).
  Sonar(const SonarParams& params, uint64_t seed, std::vector<Box> solids = {});
  // Range along body -z to the floor, or to a solid below (with params.solids).
  SonarSample Sample(double stamp, const BodyState& s);
  const SonarParams& Params() const { return params_; }

 private:
  SonarParams params_;
  Gaussian noise_;
  std::vector<Box> solids_;
  std::mt19937_64 edge_rng_;
};

class Navdata {
 public:
  Navdata(const NavdataParams& params, uint64_t seed);
  NavdataSample Sample(double stamp, const BodyState& s, FlightState state, const OnboardEstimator& estimator,
                       const ImuSample& last_imu, double battery_percent);

 private:
  NavdataParams params_;
  Gaussian noise_;
};

}  // namespace imav::sim
