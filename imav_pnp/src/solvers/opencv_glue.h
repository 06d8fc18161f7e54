// Calls into OpenCV's solvePnPGeneric on a PreparedProblem: centred local object points and
// undistorted pixels with the problem's K and no distortion (the points are undistorted once).
#pragma once

#include <opencv2/calib3d.hpp>

#include "imav_pnp/solvers/solver.h"

namespace imav::pnp {

int SolveWithOpenCv(const PreparedProblem& problem, cv::SolvePnPMethod flag, std::vector<Pose>* poses,
                    std::string* failure);

}  // namespace imav::pnp
