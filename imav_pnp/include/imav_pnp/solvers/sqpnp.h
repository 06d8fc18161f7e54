// OpenCV SOLVEPNP_SQPNP (Terzakis, Lourakis 2020): the global optimum of the algebraic object-space
// error; one solution.
// Signature and conventions: solvers/solver.h.
#pragma once

#include "imav_pnp/solvers/solver.h"

namespace imav::pnp {

int SolveSqpnp(const PreparedProblem& problem, const PnpOptions& options, std::vector<Pose>* poses, std::string* failure);

}  // namespace imav::pnp
