#include "imav_pnp/refine.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>

#include "imav_common/so3.h"

namespace imav::pnp {
namespace {

// The prior's residual and its Jacobian with respect to the local-frame perturbation.
void PriorTerm(const PreparedProblem& p, const Pose& local, Eigen::Matrix<double, 6, 1>* e,
               Matrix6d* J) {
  const Pose object = p.ToObject(local);
  const Eigen::Vector3d er = Log(object.R * p.prior->R.transpose());
  e->head<3>() = er;
  e->tail<3>() = object.t - p.prior->t;
  if (J) {
    Matrix6d De = Matrix6d::Zero();  // d e / d (w, t)_obj
    De.topLeftCorner<3, 3>() = LeftJacobianInverse(er);
    De.bottomRightCorner<3, 3>().setIdentity();
    *J = De * p.LocalToObjectJacobian(local);
  }
}

}  // namespace

double PoseCost(const PreparedProblem& p, const Pose& local, double min_depth) {
  double cost = 0.0;
  for (int j = 0; j < p.n; ++j) {
    const Eigen::Vector3d x = local.R * p.object_local.col(j) + local.t;
    Eigen::Vector2d px;
    if (!(x.z() >= min_depth) || !p.camera.ProjectWithJacobian(x, &px)) return std::numeric_limits<double>::infinity();
    cost += p.weight(j) * (px - p.image_px.col(j)).squaredNorm();
  }
  if (p.prior) {
    Eigen::Matrix<double, 6, 1> e;
    PriorTerm(p, local, &e, nullptr);
    cost += e.dot(p.prior_information * e);
  }
  return cost;
}

bool NormalEquations(const PreparedProblem& p, const Pose& local, double min_depth, bool with_prior, Matrix6d* H,
                     Eigen::Matrix<double, 6, 1>* g, double* cost) {
  H->setZero();
  g->setZero();
  *cost = 0.0;
  for (int j = 0; j < p.n; ++j) {
    const Eigen::Vector3d Rx = local.R * p.object_local.col(j);
    const Eigen::Vector3d x = Rx + local.t;
    Eigen::Vector2d px;
    Eigen::Matrix<double, 2, 3> Jp;
    if (!(x.z() >= min_depth) || !p.camera.ProjectWithJacobian(x, &px, &Jp)) return false;
    Eigen::Matrix<double, 2, 6> J;
    J.leftCols<3>() = -Jp * Hat(Rx);  // d x / d w = -[R X]x for R <- Exp(w) R
    J.rightCols<3>() = Jp;
    const Eigen::Vector2d r = px - p.image_px.col(j);
    H->noalias() += p.weight(j) * J.transpose() * J;
    g->noalias() += p.weight(j) * J.transpose() * r;
    *cost += p.weight(j) * r.squaredNorm();
  }
  if (with_prior && p.prior) {
    Eigen::Matrix<double, 6, 1> e;
    Matrix6d Je;
    PriorTerm(p, local, &e, &Je);
    *H += Je.transpose() * p.prior_information * Je;
    *g += Je.transpose() * p.prior_information * e;
    *cost += e.dot(p.prior_information * e);
  }
  return true;
}

RefineResult RefinePose(const PreparedProblem& p, const Pose& start_local, int max_iterations, double min_depth) {
  RefineResult out;
  out.pose = start_local;
  Matrix6d H;
  Eigen::Matrix<double, 6, 1> g;
  if (!NormalEquations(p, out.pose, min_depth, true, &H, &g, &out.cost)) {
    out.cost = std::numeric_limits<double>::infinity();
    return out;
  }
  double lambda = 1e-6;  // relative damping on diag(H): starts as Gauss-Newton
  Matrix6d trial_H;
  Eigen::Matrix<double, 6, 1> trial_g;
  for (out.iterations = 0; out.iterations < max_iterations; ++out.iterations) {
    Matrix6d A = H;
    A.diagonal() *= 1.0 + lambda;
    const Eigen::Matrix<double, 6, 1> step = -A.llt().solve(g);  // A is positive definite
    if (!step.allFinite()) break;
    Pose trial;
    trial.R = Exp(step.head<3>()) * out.pose.R;
    trial.t = out.pose.t + step.tail<3>();
    // The model's decrease for this step, -2 g.step - step.H.step. Below 1e-8 (cost units: chi^2
    // with sigmas) or 1e-12 of the cost the pose is within about 1e-4 standard deviations of the
    // minimum: take this last, tiny step and stop.
    const double predicted = -2.0 * g.dot(step) - step.dot(H * step);
    if (predicted <= std::max(1e-8, 1e-12 * out.cost)) {
      const double last_cost = PoseCost(p, trial, min_depth);
      if (last_cost <= out.cost) {
        out.pose = trial;
        out.cost = last_cost;
      }
      out.converged = true;
      break;
    }
    double trial_cost = 0.0;
    if (NormalEquations(p, trial, min_depth, true, &trial_H, &trial_g, &trial_cost) && trial_cost < out.cost) {
      out.pose = trial;
      out.cost = trial_cost;
      H = trial_H;
      g = trial_g;
      lambda = std::max(lambda * 0.1, 1e-9);
    } else {
      lambda *= 10.0;
      if (lambda > 1e8) {  // no step lowers the cost: at the minimum to rounding
        out.converged = true;
        break;
      }
    }
  }
  return out;
}

Pose PlanarFlip(const Pose& local) {
  const Eigen::Vector3d d = local.t.normalized();
  const Eigen::Matrix3d mirror = Eigen::Matrix3d::Identity() - 2.0 * d * d.transpose();
  return {mirror * local.R * Eigen::Vector3d(1.0, 1.0, -1.0).asDiagonal(), local.t};
}

}  // namespace imav::pnp
