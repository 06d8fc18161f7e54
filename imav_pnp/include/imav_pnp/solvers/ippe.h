// OpenCV SOLVEPNP_IPPE (Collins, Bartoli 2014): coplanar points only; both solutions of the planar
// two-fold ambiguity, sorted by reprojection error.
// Signature and conventions: solvers/solver.h.
#pragma once

#include "imav_pnp/solvers/solver.h"

namespace imav::pnp {

int SolveIppe(const PreparedProblem& problem, const PnpOptions& options, std::vector<Pose>* poses, std::string* failure);

}  // namespace imav::pnp
