#include "imav_ekf/updates.h"

#include <cmath>

#include <Eigen/Cholesky>

#include "imav_common/so3.h"

namespace imav::ekf {
namespace {

template <int M>
UpdateOutcome GatedUpdate(NominalState& x, ErrorCov& P, const Eigen::Matrix<double, M, 1>& r,
                          const Eigen::Matrix<double, M, kErrorDim>& H, const Eigen::Matrix<double, M, M>& R,
                          double gate) {
  UpdateOutcome out;
  out.used = true;
  out.dof = M;
  out.gate = gate > 0.0 ? gate : ChiSquare99(M);
  const Eigen::Matrix<double, kErrorDim, M> PHt = P * H.transpose();
  const Eigen::Matrix<double, M, M> S = H * PHt + R;
  const Eigen::LLT<Eigen::Matrix<double, M, M>> llt(S);
  if (llt.info() != Eigen::Success) {  // not positive definite: cannot judge, do not fuse
    out.used = false;
    return out;
  }
  out.nis = r.dot(llt.solve(r));
  out.innovation.template head<M>() = r;
  out.innovation_sigma.template head<M>() = S.diagonal().cwiseSqrt();
  if (!std::isfinite(out.nis) || out.nis > out.gate) return out;
  out.accepted = true;
  const Eigen::Matrix<double, kErrorDim, M> K = llt.solve(PHt.transpose()).transpose();
  InjectError(x, K * r);
  P -= K * PHt.transpose();
  P = 0.5 * (P + P.transpose()).eval();
  return out;
}

// Keeps the rows of an N-dimensional model that the mask selects (M of them) and updates with them.
template <int N, int M>
UpdateOutcome SelectAndUpdate(NominalState& x, ErrorCov& P, const Eigen::Matrix<double, N, 1>& r,
                              const Eigen::Matrix<double, N, kErrorDim>& H, const Eigen::Matrix<double, N, N>& R,
                              const int* rows, double gate) {
  if constexpr (M > N) {
    return {};
  } else {
    Eigen::Matrix<double, M, 1> rs;
    Eigen::Matrix<double, M, kErrorDim> Hs;
    Eigen::Matrix<double, M, M> Rs;
    for (int i = 0; i < M; ++i) {
      rs(i) = r(rows[i]);
      Hs.row(i) = H.row(rows[i]);
      for (int j = 0; j < M; ++j) Rs(i, j) = R(rows[i], rows[j]);
    }
    return GatedUpdate<M>(x, P, rs, Hs, Rs, gate);
  }
}

template <int N>
UpdateOutcome MaskedUpdate(NominalState& x, ErrorCov& P, const Eigen::Matrix<double, N, 1>& r,
                           const Eigen::Matrix<double, N, kErrorDim>& H, const Eigen::Matrix<double, N, N>& R,
                           const std::array<bool, N>& mask, double gate) {
  int rows[N];
  int m = 0;
  for (int i = 0; i < N; ++i) {
    if (mask[i]) rows[m++] = i;
  }
  if (m == N) return GatedUpdate<N>(x, P, r, H, R, gate);
  switch (m) {
    case 1: return SelectAndUpdate<N, 1>(x, P, r, H, R, rows, gate);
    case 2: return SelectAndUpdate<N, 2>(x, P, r, H, R, rows, gate);
    case 3: return SelectAndUpdate<N, 3>(x, P, r, H, R, rows, gate);
    case 4: return SelectAndUpdate<N, 4>(x, P, r, H, R, rows, gate);
    case 5: return SelectAndUpdate<N, 5>(x, P, r, H, R, rows, gate);
    default: return {};
  }
}

}  // namespace

double OffsetPositionSigma(const PoseMeasurement& m, const PoseInput& cfg) {
  return std::max(cfg.position_sigma_correlated, cfg.position_sigma_correlated_per_m * m.range);
}

Matrix6d PoseNoise(const PoseMeasurement& m, const PoseInput& cfg) {
  Matrix6d R = 0.5 * (m.cov + m.cov.transpose());
  for (int i = 0; i < 6; ++i) {
    const double floor = i < 3 ? cfg.position_sigma_floor : cfg.orientation_sigma_floor;
    R(i, i) = std::max(R(i, i), floor * floor);  // raising a diagonal keeps R positive definite
  }
  return R;
}

Linearised<6> PoseModel(const NominalState& x, const PoseMeasurement& m) {
  Linearised<6> l;
  // The pose measures p + op and Exp(oq) q (the offsets: state.h).
  l.r.head<3>() = m.p - (x.p + x.op);
  const Eigen::Vector3d rq = LogQ(m.q * x.q.conjugate());
  l.r.tail<3>() = rq - x.oq;
  l.H.setZero();
  l.H.block<3, 3>(0, kP).setIdentity();
  l.H.block<3, 3>(0, kOp).setIdentity();
  // q Exp(dtheta) = Exp(R dtheta) q, so Log(q_m (q Exp(dtheta))^-1) = Log(Exp(rq) Exp(-R dtheta))
  // = rq - Jr^-1(rq) R dtheta.
  l.H.block<3, 3>(3, kTh) = RightJacobianInverse(rq) * x.q.toRotationMatrix();
  l.H.block<3, 3>(3, kOq).setIdentity();
  return l;
}

Linearised<1> AltitudeModel(const NominalState& x, const AltitudeMeasurement& m) {
  const Eigen::Matrix3d R = x.q.toRotationMatrix();
  const double c = R(2, 2);  // cosine of the tilt: the body z axis's world z component
  Linearised<1> l;
  l.r(0) = m.range - x.p.z() / c;
  l.H.setZero();
  l.H(0, kP + 2) = 1.0 / c;
  // d(R_zz)/d(dtheta) = -e3^T R [e3]x, so d(p_z / R_zz)/d(dtheta) = p_z / R_zz^2 e3^T R [e3]x.
  l.H.block<1, 3>(0, kTh) = (x.p.z() / (c * c)) * R.row(2) * Hat(Eigen::Vector3d::UnitZ());
  return l;
}

Linearised<3> VelocityModel(const NominalState& x, const VelocityMeasurement& m) {
  const Eigen::Matrix3d Rt = x.q.toRotationMatrix().transpose();
  const Eigen::Vector3d v_body = Rt * x.v;
  Linearised<3> l;
  l.r = m.v_body - (v_body + x.bv);
  l.H.setZero();
  l.H.block<3, 3>(0, kV) = Rt;
  l.H.block<3, 3>(0, kTh) = Hat(v_body);  // (R Exp(dtheta))^T v = R^T v + [R^T v]x dtheta
  l.H.block<3, 3>(0, kBv) = Eigen::Matrix3d::Identity();
  return l;
}

UpdateOutcome UpdatePose(NominalState& x, ErrorCov& P, const PoseMeasurement& m, const PoseInput& cfg,
                         const Eigen::Vector3d& angular_velocity_body) {
  const Linearised<6> l = PoseModel(x, m);
  Matrix6d R = PoseNoise(m, cfg);
  const double time_sigma = m.time_sigma >= 0.0 ? m.time_sigma : cfg.time_sigma;
  if (time_sigma > 0.0) {
    // The pose's moment is known to time_sigma only (a driver stamping on arrival, a jittering
    // link): an error dt moves the pose by v dt and turns it by omega dt (world axes).
    Eigen::Matrix<double, 6, 1> rate;
    rate << x.v, x.q * angular_velocity_body;
    R += (time_sigma * time_sigma) * rate * rate.transpose();
  }
  return MaskedUpdate<6>(x, P, l.r, l.H, R, cfg.mask, cfg.gate);
}

UpdateOutcome UpdateAltitude(NominalState& x, ErrorCov& P, const AltitudeMeasurement& m, const AltitudeInput& cfg) {
  if (x.q.toRotationMatrix()(2, 2) < std::cos(cfg.max_tilt)) return {};
  const Linearised<1> l = AltitudeModel(x, m);
  const Eigen::Matrix<double, 1, 1> Rn = Eigen::Matrix<double, 1, 1>::Constant(cfg.sigma * cfg.sigma);
  return GatedUpdate<1>(x, P, l.r, l.H, Rn, cfg.gate);
}

UpdateOutcome UpdateVelocity(NominalState& x, ErrorCov& P, const VelocityMeasurement& m, const VelocityInput& cfg) {
  const Linearised<3> l = VelocityModel(x, m);
  const Eigen::Matrix3d Rn = Eigen::Matrix3d::Identity() * (cfg.sigma * cfg.sigma);
  return MaskedUpdate<3>(x, P, l.r, l.H, Rn, cfg.mask, cfg.gate);
}

}  // namespace imav::ekf
