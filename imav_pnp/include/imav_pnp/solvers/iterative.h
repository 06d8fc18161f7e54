// OpenCV SOLVEPNP_ITERATIVE: a homography (planar points) or DLT start, then Levenberg-Marquardt on
// the pixel error; one solution.
// Signature and conventions: solvers/solver.h.
#pragma once

#include "imav_pnp/solvers/solver.h"

namespace imav::pnp {

int SolveIterative(const PreparedProblem& problem, const PnpOptions& options, std::vector<Pose>* poses, std::string* failure);

}  // namespace imav::pnp
