// IMU prediction of the nominal state and of the error-state covariance between two IMU samples.
//
// Nominal (bias-corrected rates and forces, gravity g = (0, 0, -gravity)):
//   q1 = q0 * Exp(w dt), w = (w_a + w_b)/2 - bg
//   a_i = R_i (f_i - ba) + g,  v1 = v0 + (a_0 + a_1) dt / 2,  p1 = p0 + v0 dt + (a_0/3 + a_1/6) dt^2
// (exact for an acceleration linear in time). Error state (Sola, "Quaternion kinematics for the
// error-state Kalman filter", 2017, local attitude error):
//   dp' = dv,  dv' = -R [f - ba]x dtheta - R dba - R n_a,  dtheta' = -[w]x dtheta - dbg - n_g,
//   dbg' = n_bg,  dba' = n_ba,  dbv' = n_bv,
//   dop' = -dop / tau + n_op,  doq' = -doq / tau + n_oq (first-order Gauss-Markov; the nominal
//   offsets decay likewise), discretised exactly: Exp(-dt / tau), sigma^2 (1 - Exp(-2 dt / tau)),
// discretised to first order (plus the dt^2 terms of dp) with the exact attitude transition
// Exp(w dt)^T, and the process noise of white noise densities integrated over dt.
#pragma once

#include "imav_ekf/params.h"
#include "imav_ekf/state.h"

namespace imav::ekf {

// The poses' offset process (PoseInput's correlated sigmas and time).
struct PoseOffsetModel {
  double position_sigma = 0.0;     // m, stationary
  double orientation_sigma = 0.0;  // rad
  double correlation_time = 1.0;   // s
};

// Moves x and P from a.t to b.t (no-op when b.t <= a.t).
void Propagate(NominalState& x, ErrorCov& P, const ImuSample& a, const ImuSample& b, const ImuNoise& noise,
               double velocity_bias_random_walk, double gravity, const PoseOffsetModel& offset = {});

// The IMU reading at time t, linear between a and b (clamped to them).
ImuSample Interpolate(const ImuSample& a, const ImuSample& b, double t);

}  // namespace imav::ekf
