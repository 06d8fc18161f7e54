// Maximum-likelihood pose refinement: Levenberg-Marquardt on SO(3) x R^3.
//
// Minimises  E(R, t) = sum_j w_j |proj(R X_j + t) - u_j|^2  +  e^T Lambda e
// over the local-frame pose, with proj the full camera model (K and plumb_bob, so the residuals
// are in pixels of the image as received), w_j = 1 / sigma_j^2 (1 without sigmas), and, when a
// prior is given, e = (Log(R_obj R_prior^T), t_obj - t_prior) with Lambda its information.
// Steps are left perturbations R <- Exp(dw) R, t <- t + dt. Steps that would put a point behind
// the camera (depth < min_depth) are rejected like steps that raise E.
#pragma once

#include "imav_pnp/prepared_problem.h"

namespace imav::pnp {

struct RefineResult {
  Pose pose;        // local frame
  double cost = 0.0;
  int iterations = 0;
  bool converged = false;
};

// E at a local-frame pose; +infinity when a point is closer than min_depth.
double PoseCost(const PreparedProblem& p, const Pose& local, double min_depth);

// The Gauss-Newton system of E at a local-frame pose: H = J^T W J (+ prior information),
// g = J^T W r (+ prior gradient). False when a point is closer than min_depth.
bool NormalEquations(const PreparedProblem& p, const Pose& local, double min_depth, bool with_prior, Matrix6d* H,
                     Eigen::Matrix<double, 6, 1>* g, double* cost);

RefineResult RefinePose(const PreparedProblem& p, const Pose& start_local, int max_iterations, double min_depth);

// The other pose of the planar two-fold ambiguity, to first order: the plane's tilt mirrored
// about the ray to its centroid, R' = (I - 2 d d^T) R diag(1, 1, -1), t' = t, d = t / |t|. For
// points on the local plane z = 0 it moves every point along the depth of that ray only, so the
// image barely changes; refining both starts finds both minima. Needs coplanar local points.
Pose PlanarFlip(const Pose& local);

}  // namespace imav::pnp
