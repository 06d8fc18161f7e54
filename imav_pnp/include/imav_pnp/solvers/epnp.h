// OpenCV SOLVEPNP_EPNP (Lepetit, Moreno-Noguer, Fua 2009), unchanged. Degenerate for exactly
// coplanar points: its four control points come from a PCA of the object points and the fourth
// collapses onto the centroid. Kept faithful on purpose: the paper's EPnP row depends on it.
// Signature and conventions: solvers/solver.h.
#pragma once

#include "imav_pnp/solvers/solver.h"

namespace imav::pnp {

int SolveEpnp(const PreparedProblem& problem, const PnpOptions& options, std::vector<Pose>* poses, std::string* failure);

}  // namespace imav::pnp
