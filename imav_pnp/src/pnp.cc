#include "imav_pnp/pnp.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "imav_pnp/covariance.h"
#include "imav_pnp/prepared_problem.h"
#include "imav_pnp/refine.h"
#include "imav_pnp/solvers/epnp.h"
#include "imav_pnp/solvers/ippe.h"
#include "imav_pnp/solvers/iterative.h"
#include "imav_pnp/solvers/refined.h"
#include "imav_pnp/solvers/rpnp.h"
#include "imav_pnp/solvers/sqpnp.h"

namespace imav::pnp {
namespace {

struct MethodEntry {
  Method method;
  const char* name;
  SolverFunction solve;
};

constexpr MethodEntry kMethods[] = {
    {Method::kIterative, "iterative", SolveIterative}, {Method::kEpnp, "epnp", SolveEpnp},
    {Method::kRpnp, "rpnp", SolveRpnp},                {Method::kIppe, "ippe", SolveIppe},
    {Method::kSqpnp, "sqpnp", SolveSqpnp},             {Method::kRefined, "refined", SolveRefined},
};

const MethodEntry& Entry(Method m) {
  for (const auto& e : kMethods) {
    if (e.method == m) return e;
  }
  return kMethods[0];
}

// Why an object-frame pose is unusable, or "" when every point is in front and it is finite.
std::string CheckPose(const PreparedProblem& p, const Pose& local, double min_depth) {
  if (!local.R.allFinite() || !local.t.allFinite()) return "the solution is not finite";
  for (int j = 0; j < p.n; ++j) {
    const double z = (local.R * p.object_local.col(j) + local.t).z();
    if (!(z >= min_depth)) {
      std::ostringstream s;
      s << "the solution puts point " << j << " behind the camera (depth " << z << " m)";
      return s.str();
    }
  }
  return "";
}

double ReprojectionRms(const PreparedProblem& p, const Pose& local) {
  double sum = 0.0;
  for (int j = 0; j < p.n; ++j) {
    Eigen::Vector2d px;
    if (!p.camera.ProjectWithJacobian(local.R * p.object_local.col(j) + local.t, &px)) {
      return std::numeric_limits<double>::infinity();
    }
    sum += (px - p.image_px.col(j)).squaredNorm();
  }
  return std::sqrt(sum / p.n);
}

}  // namespace

const std::vector<Method>& AllMethods() {
  static const std::vector<Method> all = [] {
    std::vector<Method> v;
    for (const auto& e : kMethods) v.push_back(e.method);
    return v;
  }();
  return all;
}

std::string MethodName(Method m) { return Entry(m).name; }

bool ParseMethod(const std::string& name, Method* m) {
  for (const auto& e : kMethods) {
    if (name == e.name) {
      *m = e.method;
      return true;
    }
  }
  return false;
}

PnpResult SolvePnp(Method method, const PnpProblem& problem, const PnpOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  PnpResult result;
  result.method = method;
  result.num_points = static_cast<int>(problem.object_points.size());
  auto finish = [&](const std::string& status) {
    result.ok = status == "ok";
    result.status = status;
    result.time_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
    return result;
  };

  PreparedProblem p;
  if (std::string e = Prepare(problem, options.coplanar_tolerance, &p); !e.empty()) return finish(e);
  std::vector<Pose> poses;
  std::string failure;
  if (Entry(method).solve(p, options, &poses, &failure) == 0) return finish(failure);

  // Keep the finite candidates with every point in front; rank them by the same cost the
  // refinement minimises (weighted pixel error plus the prior), so a prior picks between the
  // planar two-fold solutions for every method alike.
  std::vector<std::pair<double, Pose>> kept;
  std::string first_rejection;
  for (const Pose& local : poses) {
    const std::string why = CheckPose(p, local, options.min_depth_m);
    if (!why.empty()) {
      if (first_rejection.empty()) first_rejection = why;
      continue;
    }
    kept.emplace_back(PoseCost(p, local, options.min_depth_m), local);
  }
  if (kept.empty()) return finish(first_rejection);
  std::stable_sort(kept.begin(), kept.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [cost, local] : kept) {
    const Pose object = p.ToObject(local);
    result.candidates.push_back({object.R, object.t, ReprojectionRms(p, local)});
  }
  const Pose& best = kept.front().second;
  result.R = result.candidates.front().R;
  result.t = result.candidates.front().t;
  result.reproj_rms_px = result.candidates.front().reproj_rms_px;
  if (!(result.reproj_rms_px <= options.max_reproj_rms_px)) {
    std::ostringstream s;
    s << "reprojection RMS " << result.reproj_rms_px << " px exceeds " << options.max_reproj_rms_px << " px";
    return finish(s.str());
  }
  const PoseCovarianceResult cov = PoseCovariance(p, best, options.min_depth_m, options.min_estimated_sigma_px);
  if (!cov.ok) return finish(cov.failure);
  result.covariance = cov.covariance;
  result.sigma_px = cov.sigma_px;
  result.sigma_estimated = cov.sigma_estimated;
  for (const Eigen::Vector3d& X : problem.object_points) result.range_m += (result.R * X + result.t).norm();
  result.range_m /= static_cast<double>(problem.object_points.size());
  return finish("ok");
}

}  // namespace imav::pnp
