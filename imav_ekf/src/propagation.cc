#include "imav_ekf/propagation.h"

#include <cmath>

#include "imav_common/so3.h"

namespace imav::ekf {

ImuSample Interpolate(const ImuSample& a, const ImuSample& b, double t) {
  if (t <= a.t) return a;
  if (t >= b.t) return b;
  const double s = (t - a.t) / (b.t - a.t);
  ImuSample out;
  out.t = t;
  out.gyro = a.gyro + s * (b.gyro - a.gyro);
  out.accel = a.accel + s * (b.accel - a.accel);
  return out;
}

void Propagate(NominalState& x, ErrorCov& P, const ImuSample& a, const ImuSample& b, const ImuNoise& noise,
               double velocity_bias_random_walk, double gravity, const PoseOffsetModel& offset) {
  const double dt = b.t - a.t;
  if (!(dt > 0.0)) return;
  const Eigen::Vector3d w = 0.5 * (a.gyro + b.gyro) - x.bg;
  const Eigen::Vector3d f0 = a.accel - x.ba;
  const Eigen::Vector3d f1 = b.accel - x.ba;
  const Eigen::Vector3d g(0.0, 0.0, -gravity);

  const Eigen::Matrix3d R0 = x.q.toRotationMatrix();
  const Eigen::Quaterniond dq = ExpQ(w * dt);
  const Eigen::Quaterniond q1 = (x.q * dq).normalized();
  const Eigen::Matrix3d R1 = q1.toRotationMatrix();
  const Eigen::Vector3d a0 = R0 * f0 + g;
  const Eigen::Vector3d a1 = R1 * f1 + g;
  x.p += x.v * dt + (a0 / 3.0 + a1 / 6.0) * (dt * dt);
  x.v += 0.5 * (a0 + a1) * dt;
  x.q = q1;
  const double decay = std::exp(-dt / offset.correlation_time);
  x.op *= decay;
  x.oq *= decay;

  // F = I + sparse 3x3 blocks; P <- F P F^T block by block (about a fifth of the dense cost).
  const Eigen::Matrix3d Rm = 0.5 * (R0 + R1);
  const Eigen::Matrix3d RmF = Rm * Hat(0.5 * (f0 + f1));
  const Eigen::Matrix3d F_vth = -dt * RmF;
  const Eigen::Matrix3d F_vba = -dt * Rm;
  const Eigen::Matrix3d F_pth = (0.5 * dt) * F_vth;
  const Eigen::Matrix3d F_pba = (0.5 * dt) * F_vba;
  const Eigen::Matrix3d F_thth = dq.toRotationMatrix().transpose();

  constexpr int N = kErrorDim;
  ErrorCov A;  // F P
  A.block<3, N>(kP, 0) = P.block<3, N>(kP, 0) + dt * P.block<3, N>(kV, 0) + F_pth * P.block<3, N>(kTh, 0) +
                         F_pba * P.block<3, N>(kBa, 0);
  A.block<3, N>(kV, 0) = P.block<3, N>(kV, 0) + F_vth * P.block<3, N>(kTh, 0) + F_vba * P.block<3, N>(kBa, 0);
  A.block<3, N>(kTh, 0) = F_thth * P.block<3, N>(kTh, 0) - dt * P.block<3, N>(kBg, 0);
  A.block<9, N>(kBg, 0) = P.block<9, N>(kBg, 0);  // the three biases: random walks
  A.block<6, N>(kOp, 0) = decay * P.block<6, N>(kOp, 0);  // the offsets: Gauss-Markov

  // P = A F^T
  P.block<N, 3>(0, kP) = A.block<N, 3>(0, kP) + dt * A.block<N, 3>(0, kV) + A.block<N, 3>(0, kTh) * F_pth.transpose() +
                         A.block<N, 3>(0, kBa) * F_pba.transpose();
  P.block<N, 3>(0, kV) =
      A.block<N, 3>(0, kV) + A.block<N, 3>(0, kTh) * F_vth.transpose() + A.block<N, 3>(0, kBa) * F_vba.transpose();
  P.block<N, 3>(0, kTh) = A.block<N, 3>(0, kTh) * F_thth.transpose() - dt * A.block<N, 3>(0, kBg);
  P.block<N, 9>(0, kBg) = A.block<N, 9>(0, kBg);
  P.block<N, 6>(0, kOp) = decay * A.block<N, 6>(0, kOp);

  // Process noise: white accelerometer noise integrated into v (and p), gyro noise into theta,
  // random walks into the biases.
  const double qa = noise.accel_noise_density * noise.accel_noise_density;
  const double qg = noise.gyro_noise_density * noise.gyro_noise_density;
  const double qbg = noise.gyro_bias_random_walk * noise.gyro_bias_random_walk;
  const double qba = noise.accel_bias_random_walk * noise.accel_bias_random_walk;
  const double qbv = velocity_bias_random_walk * velocity_bias_random_walk;
  const double kept = 1.0 - decay * decay;
  const double qop = offset.position_sigma * offset.position_sigma * kept;
  const double qoq = offset.orientation_sigma * offset.orientation_sigma * kept;
  for (int i = 0; i < 3; ++i) {
    P(kP + i, kP + i) += qa * dt * dt * dt / 3.0;
    P(kP + i, kV + i) += qa * dt * dt / 2.0;
    P(kV + i, kP + i) += qa * dt * dt / 2.0;
    P(kV + i, kV + i) += qa * dt;
    P(kTh + i, kTh + i) += qg * dt;
    P(kBg + i, kBg + i) += qbg * dt;
    P(kBa + i, kBa + i) += qba * dt;
    P(kBv + i, kBv + i) += qbv * dt;
    P(kOp + i, kOp + i) += qop;
    P(kOq + i, kOq + i) += qoq;
  }
  P = 0.5 * (P + P.transpose()).eval();
}

}  // namespace imav::ekf
