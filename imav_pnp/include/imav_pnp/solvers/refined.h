// The paper's missing post-process ("PO"): a robust start, then maximum-likelihood refinement.
//
// Starts: for coplanar points RPnP's best solution and its planar flip (refine.h: the other pose
// of the two-fold ambiguity), so both minima are found; RPnP's candidates otherwise. (IPPE's two
// solutions would serve as well but OpenCV's IPPE costs about three RPnP solves.) Each start is
// refined by Levenberg-Marquardt on SO(3) x R^3 (refine.h): pixel residuals of the full camera
// model weighted by 1/sigma^2, plus the pose prior when one is given. The candidates are returned sorted by that
// cost, so with a prior the choice between the two planar solutions is the posterior's.
// Preconditions: as RPnP; options.max_refine_iterations bounds each refinement.
#pragma once

#include "imav_pnp/solvers/solver.h"

namespace imav::pnp {

int SolveRefined(const PreparedProblem& problem, const PnpOptions& options, std::vector<Pose>* poses, std::string* failure);

}  // namespace imav::pnp
