#include "imav_pnp/solvers/refined.h"

#include <algorithm>
#include <cmath>

#include "imav_common/so3.h"
#include "imav_pnp/refine.h"
#include "imav_pnp/solvers/rpnp.h"

namespace imav::pnp {

int SolveRefined(const PreparedProblem& p, const PnpOptions& options, std::vector<Pose>* poses, std::string* failure) {
  poses->clear();
  std::vector<Pose> starts;
  std::string why;
  if (SolveRpnp(p, options, &starts, &why) == 0) {
    *failure = "refined: no initial solution (" + why + ")";
    return 0;
  }
  if (p.coplanar) starts = {starts.front(), PlanarFlip(starts.front())};
  std::vector<RefineResult> refined;
  for (const Pose& start : starts) {
    RefineResult r = RefinePose(p, start, options.max_refine_iterations, options.min_depth_m);
    if (!std::isfinite(r.cost)) continue;  // the start itself had a point behind the camera
    const bool duplicate = std::any_of(refined.begin(), refined.end(), [&](const RefineResult& o) {
      return RotationAngle(o.pose.R, r.pose.R) < 1e-9 && (o.pose.t - r.pose.t).norm() < 1e-9 * (1.0 + r.pose.t.norm());
    });
    if (!duplicate) refined.push_back(r);
  }
  if (refined.empty()) {
    *failure = "refined: every initial solution put a point behind the camera";
    return 0;
  }
  std::sort(refined.begin(), refined.end(), [](const auto& a, const auto& b) { return a.cost < b.cost; });
  for (const auto& r : refined) poses->push_back(r.pose);
  return static_cast<int>(poses->size());
}

}  // namespace imav::pnp
