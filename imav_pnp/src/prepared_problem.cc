#include "imav_pnp/prepared_problem.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "imav_common/so3.h"
#include "imav_pnp/projection.h"

namespace imav::pnp {
namespace {

std::string Index(const char* what, int j) { return std::string(what) + "[" + std::to_string(j) + "]"; }

std::string CheckCamera(const Eigen::Matrix3d& K, const std::array<double, 5>& dist) {
  if (!K.allFinite()) return "camera matrix K has a non-finite entry";
  if (!(K(0, 0) > 0.0) || !(K(1, 1) > 0.0)) return "camera matrix K: focal lengths must be positive";
  if (K(1, 0) != 0.0 || K(2, 0) != 0.0 || K(2, 1) != 0.0 || K(2, 2) != 1.0) {
    return "camera matrix K must be upper triangular with K[2][2] = 1";
  }
  for (double d : dist) {
    if (!std::isfinite(d)) return "distortion has a non-finite coefficient";
  }
  return "";
}

std::string CheckPrior(const PosePrior& prior, Matrix6d* information) {
  if (!prior.R.allFinite() || !prior.t.allFinite() || !prior.covariance.allFinite()) {
    return "pose prior has a non-finite entry";
  }
  if ((prior.R.transpose() * prior.R - Eigen::Matrix3d::Identity()).norm() > 1e-6 || prior.R.determinant() < 0.0) {
    return "pose prior: R is not a rotation";
  }
  const int dim = prior.has_translation ? 6 : 3;
  const Eigen::MatrixXd C = prior.covariance.topLeftCorner(dim, dim);
  if ((C - C.transpose()).norm() > 1e-9 * (1.0 + C.norm())) return "pose prior: covariance is not symmetric";
  Eigen::LLT<Eigen::MatrixXd> llt(C);
  if (llt.info() != Eigen::Success) return "pose prior: covariance is not positive definite";
  information->setZero();
  information->topLeftCorner(dim, dim) = llt.solve(Eigen::MatrixXd::Identity(dim, dim));
  return "";
}

}  // namespace

Pose PreparedProblem::ToObject(const Pose& local) const {
  Pose object;
  object.R = local.R * local_R.transpose();
  object.t = local.t - object.R * local_origin;
  return object;
}

Pose PreparedProblem::ToLocal(const Pose& object) const {
  Pose local;
  local.R = object.R * local_R;
  local.t = object.t + object.R * local_origin;
  return local;
}

Matrix6d PreparedProblem::LocalToObjectJacobian(const Pose& local) const {
  // t_obj = t_loc - R_obj c; a left rotation perturbation w moves it by [R_obj c]x w.
  Matrix6d T = Matrix6d::Identity();
  T.block<3, 3>(3, 0) = Hat(ToObject(local).R * local_origin);
  return T;
}

std::string Prepare(const PnpProblem& problem, double coplanar_tolerance, PreparedProblem* out) {
  if (const std::string e = CheckCamera(problem.K, problem.dist); !e.empty()) return e;
  const int n = static_cast<int>(problem.object_points.size());
  if (problem.image_points.size() != problem.object_points.size()) {
    return "object and image point counts differ (" + std::to_string(n) + " vs " +
           std::to_string(problem.image_points.size()) + ")";
  }
  if (n < 4) return "fewer than 4 points (got " + std::to_string(n) + ")";
  for (int j = 0; j < n; ++j) {
    if (!problem.object_points[j].allFinite()) return Index("object_points", j) + " is not finite";
    if (!problem.image_points[j].allFinite()) return Index("image_points", j) + " is not finite";
  }
  if (!problem.sigma_px.empty()) {
    if (static_cast<int>(problem.sigma_px.size()) != n) {
      return "sigma_px has " + std::to_string(problem.sigma_px.size()) + " entries for " + std::to_string(n) + " points";
    }
    for (int j = 0; j < n; ++j) {
      if (!std::isfinite(problem.sigma_px[j]) || !(problem.sigma_px[j] > 0.0)) {
        return Index("sigma_px", j) + " must be positive and finite";
      }
    }
  }
  PreparedProblem& p = *out;
  p = PreparedProblem();
  if (problem.prior) {
    if (const std::string e = CheckPrior(*problem.prior, &p.prior_information); !e.empty()) return e;
    p.prior = problem.prior;
  }

  // Centred principal frame of the object points.
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& X : problem.object_points) centroid += X;
  centroid /= n;
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& X : problem.object_points) scatter += (X - centroid) * (X - centroid).transpose();
  const double spread = std::sqrt(scatter.trace() / n);
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if ((problem.object_points[i] - problem.object_points[j]).norm() <= 1e-9 * spread) {
        return "object points " + std::to_string(i) + " and " + std::to_string(j) + " coincide";
      }
    }
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter);  // ascending eigenvalues
  const Eigen::Vector3d lambda = eig.eigenvalues().cwiseMax(0.0);
  if (!(spread > 0.0) || std::sqrt(lambda(1) / lambda(2)) < 1e-6) return "object points are collinear";
  Eigen::Matrix3d axes;
  axes.col(0) = eig.eigenvectors().col(2);
  axes.col(1) = eig.eigenvectors().col(1);
  axes.col(2) = axes.col(0).cross(axes.col(1));
  p.local_R = axes;
  p.local_origin = centroid;
  p.out_of_plane = std::sqrt(lambda(0) / (lambda(1) + lambda(2)));
  p.coplanar = p.out_of_plane < coplanar_tolerance;

  p.n = n;
  p.camera = LensOf(problem.K, problem.dist);
  p.has_sigma = !problem.sigma_px.empty();
  p.object_local.resize(3, n);
  p.image_px.resize(2, n);
  p.ideal_px.resize(2, n);
  p.normalised.resize(2, n);
  p.bearings.resize(3, n);
  p.weight.resize(n);
  const CameraModel& camera = p.camera;
  for (int j = 0; j < n; ++j) {
    p.object_local.col(j) = axes.transpose() * (problem.object_points[j] - centroid);
    p.image_px.col(j) = problem.image_points[j];
    Eigen::Vector2d undistorted;
    if (!camera.Undistort(camera.PixelToNormalised(problem.image_points[j]), &undistorted)) {
      return Index("image_points", j) + " cannot be undistorted (far outside the lens model)";
    }
    p.normalised.col(j) = undistorted;
    p.ideal_px.col(j) = camera.NormalisedToPixel(undistorted);
    p.bearings.col(j) = undistorted.homogeneous().normalized();
    p.weight(j) = p.has_sigma ? 1.0 / (problem.sigma_px[j] * problem.sigma_px[j]) : 1.0;
  }
  if (p.coplanar) {
    // Put the points exactly on the plane z = 0: the solvers' planar paths test for it, and the
    // change is below coplanar_tolerance of the spread.
    p.object_local.row(2).setZero();
    // A plane seen edge-on images as a line: the camera sits in the plane and the pose is not
    // determined.
    const Eigen::Vector2d mean = p.normalised.rowwise().mean();
    const Eigen::Matrix2Xd d = p.normalised.colwise() - mean;
    const Eigen::Matrix2d S = d * d.transpose();
    const double middle = 0.5 * S.trace(), half = std::hypot(0.5 * (S(0, 0) - S(1, 1)), S(0, 1));
    const double l_min = std::max(middle - half, 0.0), l_max = middle + half;  // eigenvalues of S
    if (!(l_max > 0.0) || std::sqrt(l_min / l_max) < 1e-6) {
      return "image points are collinear (the camera lies in the plane of the object points)";
    }
  }
  return "";
}

}  // namespace imav::pnp
