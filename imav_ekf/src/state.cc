#include "imav_ekf/state.h"

#include <Eigen/Eigenvalues>

#include "imav_common/so3.h"

namespace imav::ekf {

void InjectError(NominalState& x, const ErrorVec& dx) {
  x.p += dx.segment<3>(kP);
  x.v += dx.segment<3>(kV);
  x.q = (x.q * ExpQ(dx.segment<3>(kTh))).normalized();
  x.bg += dx.segment<3>(kBg);
  x.ba += dx.segment<3>(kBa);
  x.bv += dx.segment<3>(kBv);
  x.op += dx.segment<3>(kOp);
  x.oq += dx.segment<3>(kOq);
}

bool IsFinite(const NominalState& x) {
  return x.p.allFinite() && x.v.allFinite() && x.q.coeffs().allFinite() && x.bg.allFinite() && x.ba.allFinite() &&
         x.bv.allFinite() && x.op.allFinite() && x.oq.allFinite();
}

double PositionSigmaMax(const ErrorCov& P) {
  const Eigen::Matrix3d Ppp = P.block<3, 3>(kP, kP);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(Ppp, Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(0.0, eig.eigenvalues().maxCoeff()));
}

}  // namespace imav::ekf
