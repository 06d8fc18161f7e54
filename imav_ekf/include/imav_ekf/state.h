// The filter's nominal state, its 24-dimensional error state and an IMU sample.
//
// Frames: world is ENU (z up, gravity (0, 0, -g)); body is base_link (x forward, y left, z up).
// q is the Hamilton quaternion of body-to-world: x_world = q * x_body.
// Error state (order of the covariance): dp (world, m), dv (world, m/s), dtheta (body, rad: the true
// attitude is q * Exp(dtheta)), dbg (rad/s), dba (m/s^2), dbv (the on-board velocity's bias, body,
// m/s: navdata's velocity drifts slowly, and dead-reckoning on it is only honest with it), dop and
// doq (the poses' shared offset: a pose measures p + op and Exp(oq) q, world axes; a camera
// calibration's error, the same from frame to frame, which the poses' own covariance does not
// carry: params.h, PoseInput). With no correlated error configured the offsets stay zero.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace imav::ekf {

constexpr int kErrorDim = 24;
constexpr int kP = 0;   // position
constexpr int kV = 3;   // velocity
constexpr int kTh = 6;  // attitude error
constexpr int kBg = 9;  // gyro bias
constexpr int kBa = 12; // accelerometer bias
constexpr int kBv = 15; // on-board (navdata) velocity bias
constexpr int kOp = 18; // the poses' position offset
constexpr int kOq = 21; // the poses' orientation offset

using ErrorCov = Eigen::Matrix<double, kErrorDim, kErrorDim>;
using ErrorVec = Eigen::Matrix<double, kErrorDim, 1>;

struct NominalState {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();   // base_link origin in world, m
  Eigen::Vector3d v = Eigen::Vector3d::Zero();   // its velocity in world, m/s
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();  // body-to-world
  Eigen::Vector3d bg = Eigen::Vector3d::Zero();  // gyro bias, rad/s (measured = true + bias)
  Eigen::Vector3d ba = Eigen::Vector3d::Zero();  // accelerometer bias, m/s^2
  Eigen::Vector3d bv = Eigen::Vector3d::Zero();  // navdata velocity bias, body, m/s (measured = true + bias)
  Eigen::Vector3d op = Eigen::Vector3d::Zero();  // poses' position offset, world, m (measured = true + op)
  Eigen::Vector3d oq = Eigen::Vector3d::Zero();  // poses' rotation offset, world axes, rad (measured = Exp(oq) q)
};

// One IMU reading: body angular velocity and specific force (what an accelerometer measures:
// acceleration minus gravity, so +g up at rest), both in base_link.
struct ImuSample {
  double t = 0.0;  // s
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();   // rad/s
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();  // m/s^2
};

// Adds an error-state correction to the nominal state (p, v, biases, offsets additive; attitude on the right).
void InjectError(NominalState& x, const ErrorVec& dx);

bool IsFinite(const NominalState& x);

// Largest one-sigma position uncertainty (square root of the largest eigenvalue of P_pp), m.
double PositionSigmaMax(const ErrorCov& P);

}  // namespace imav::ekf
