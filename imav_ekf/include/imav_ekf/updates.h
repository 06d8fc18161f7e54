// Measurement models and the chi-square-gated Kalman update shared by them.
//
// Each model gives the innovation r = z - h(x), its Jacobian H with respect to the error state
// and the measurement covariance, on the axes its mask selects. The update computes
// S = H P H^T + R and NIS = r^T S^-1 r; NIS above the gate rejects the measurement (state
// untouched), else dx = K r with K = P H^T S^-1, P = P - K S K^T, and dx is injected.
//   pose:     r = [p_m - p - op ; Log(q_m q^-1) - oq] (world axes),
//             H = [I 0 0 0 0 0 I 0 ; 0 0 Jr^-1 R 0 0 0 0 I];
//             with cfg.time_sigma, R gains [v; R w][v; R w]^T time_sigma^2 (an uncertain moment)
//   altitude: h = p_z / R_zz (range along body -z to the floor at z = 0: tilt-corrected)
//   velocity: h = R^T v (body frame), H_v = R^T, H_theta = [R^T v]x
#pragma once

#include <Eigen/Core>

#include "imav_ekf/measurements.h"
#include "imav_ekf/params.h"
#include "imav_ekf/state.h"

namespace imav::ekf {

struct UpdateOutcome {
  bool used = false;      // false: the model does not apply now (e.g. too tilted for the sonar)
  bool accepted = false;  // passed the gate and was fused
  int dof = 0;
  double nis = 0.0;
  double gate = 0.0;
  Eigen::Matrix<double, 6, 1> innovation = Eigen::Matrix<double, 6, 1>::Zero();  // first dof entries
  Eigen::Matrix<double, 6, 1> innovation_sigma = Eigen::Matrix<double, 6, 1>::Zero();
};

// A model linearised at x: innovation r = z - h(x) and H = dh/d(error state).
template <int N>
struct Linearised {
  Eigen::Matrix<double, N, 1> r;
  Eigen::Matrix<double, N, kErrorDim> H;
};
Linearised<6> PoseModel(const NominalState& x, const PoseMeasurement& m);
Linearised<1> AltitudeModel(const NominalState& x, const AltitudeMeasurement& m);
Linearised<3> VelocityModel(const NominalState& x, const VelocityMeasurement& m);

// angular_velocity_body: the body's (bias-corrected) rate at the pose's moment, for the timing term.
UpdateOutcome UpdatePose(NominalState& x, ErrorCov& P, const PoseMeasurement& m, const PoseInput& cfg,
                         const Eigen::Vector3d& angular_velocity_body = Eigen::Vector3d::Zero());
UpdateOutcome UpdateAltitude(NominalState& x, ErrorCov& P, const AltitudeMeasurement& m, const AltitudeInput& cfg);
UpdateOutcome UpdateVelocity(NominalState& x, ErrorCov& P, const VelocityMeasurement& m, const VelocityInput& cfg);

// The poses' position offset's stationary sigma for this pose (PoseInput: the larger of the fixed
// sigma and the per-metre one times the pose's range).
double OffsetPositionSigma(const PoseMeasurement& m, const PoseInput& cfg);

// The pose's measurement covariance after the floors (ROS order, world axes).
Matrix6d PoseNoise(const PoseMeasurement& m, const PoseInput& cfg);

}  // namespace imav::ekf
