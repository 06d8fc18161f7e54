// The one signature every solver shares (PoseLib style):
//
//   int SolveX(const PreparedProblem& problem, const PnpOptions& options,
//              std::vector<Pose>* poses, std::string* failure);
//
// Input: a PreparedProblem (object points in its centred local frame, image points already
// undistorted). Output: the candidate poses x_cam = R X_local + t, best first by the solver's own
// criterion, and their number; when it is 0, *failure says why. Solvers do not check cheirality
// or reprojection error: SolvePnp does that for all of them alike.
#pragma once

#include <string>
#include <vector>

#include "imav_pnp/pnp.h"
#include "imav_pnp/prepared_problem.h"

namespace imav::pnp {

using SolverFunction = int (*)(const PreparedProblem&, const PnpOptions&, std::vector<Pose>*, std::string*);

}  // namespace imav::pnp
