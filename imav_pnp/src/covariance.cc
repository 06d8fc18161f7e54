#include "imav_pnp/covariance.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "imav_common/so3.h"
#include "imav_pnp/projection.h"
#include "imav_pnp/refine.h"

namespace imav::pnp {
namespace {

bool InvertSpd(const Matrix6d& A, Matrix6d* inverse) {
  // Scale to unit diagonal first: rotation and translation blocks differ by orders of magnitude.
  const Eigen::Matrix<double, 6, 1> d = A.diagonal();
  if (!(d.minCoeff() > 0.0)) return false;
  const Eigen::Matrix<double, 6, 1> s = d.cwiseSqrt().cwiseInverse();
  const Matrix6d B = s.asDiagonal() * A * s.asDiagonal();
  Eigen::LLT<Matrix6d> llt(B);
  if (llt.info() != Eigen::Success) return false;
  // Reject near-singular geometry instead of returning a meaningless huge covariance.
  const Eigen::Matrix<double, 6, 1> l = llt.matrixLLT().diagonal();
  if (l.minCoeff() < 1e-7 * l.maxCoeff()) return false;
  *inverse = s.asDiagonal() * llt.solve(Matrix6d::Identity()) * s.asDiagonal();
  *inverse = 0.5 * (*inverse + inverse->transpose());
  return inverse->allFinite();
}

}  // namespace

PoseCovarianceResult PoseCovariance(const PreparedProblem& p, const Pose& local, double min_depth,
                                    double min_sigma_px) {
  PoseCovarianceResult out;
  Matrix6d H;
  Eigen::Matrix<double, 6, 1> g;
  double data_cost = 0.0;
  if (!NormalEquations(p, local, min_depth, false, &H, &g, &data_cost)) {
    out.failure = "a point is behind the camera";
    return out;
  }
  const Matrix6d T = p.LocalToObjectJacobian(local);
  Matrix6d prior_local = Matrix6d::Zero();
  if (p.prior) prior_local = T.transpose() * p.prior_information * T;
  Matrix6d cov_local;
  if (p.has_sigma) {
    out.sigma_px = std::sqrt(p.weight.cwiseInverse().mean());
    if (!InvertSpd(H + prior_local, &cov_local)) {
      out.failure = "covariance is singular (degenerate geometry)";
      return out;
    }
  } else {
    const double s2 = std::max(data_cost / (2.0 * p.n - 6.0), min_sigma_px * min_sigma_px);
    out.sigma_px = std::sqrt(s2);
    out.sigma_estimated = true;
    if (!InvertSpd(H + s2 * prior_local, &cov_local)) {
      out.failure = "covariance is singular (degenerate geometry)";
      return out;
    }
    cov_local *= s2;
  }
  out.covariance = T * cov_local * T.transpose();
  out.ok = out.covariance.allFinite();
  if (!out.ok) out.failure = "covariance is not finite";
  return out;
}

Matrix6d CramerRaoBound(const Eigen::Matrix3d& K, const std::array<double, 5>& dist,
                        const std::vector<Eigen::Vector3d>& object_points, const Eigen::Matrix3d& R,
                        const Eigen::Vector3d& t, double sigma_px) {
  PnpProblem problem;
  problem.K = K;
  problem.dist = dist;
  problem.object_points = object_points;
  const CameraModel camera = LensOf(K, dist);
  for (const auto& X : object_points) {
    Eigen::Vector2d px = Eigen::Vector2d::Zero();
    if (!camera.ProjectWithJacobian(R * X + t, &px)) return Matrix6d::Constant(std::nan(""));
    problem.image_points.push_back(px);  // noise-free: the bound is taken at the true pose
  }
  problem.sigma_px.assign(object_points.size(), sigma_px);
  PreparedProblem p;
  if (!Prepare(problem, 0.0, &p).empty()) return Matrix6d::Constant(std::nan(""));
  Pose object{R, t};
  Matrix6d H;
  Eigen::Matrix<double, 6, 1> g;
  double cost = 0.0;
  const Pose local = p.ToLocal(object);
  if (!NormalEquations(p, local, 0.0, false, &H, &g, &cost)) return Matrix6d::Constant(std::nan(""));
  Matrix6d cov_local;
  if (!InvertSpd(H, &cov_local)) return Matrix6d::Constant(std::nan(""));
  const Matrix6d T = p.LocalToObjectJacobian(local);
  return T * cov_local * T.transpose();
}

Eigen::Matrix3d CameraCentreCovariance(const Eigen::Matrix3d& R, const Eigen::Vector3d& t, const Matrix6d& cov) {
  Eigen::Matrix<double, 3, 6> A;
  A.leftCols<3>() = -R.transpose() * Hat(t);
  A.rightCols<3>() = -R.transpose();
  return A * cov * A.transpose();
}

}  // namespace imav::pnp
