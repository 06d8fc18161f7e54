#include "imav_pnp/solvers/ippe.h"

#include "opencv_glue.h"

namespace imav::pnp {

int SolveIppe(const PreparedProblem& problem, const PnpOptions&, std::vector<Pose>* poses, std::string* failure) {
  if (!problem.coplanar) {
    poses->clear();
    *failure = "ippe needs coplanar object points (out-of-plane spread " + std::to_string(problem.out_of_plane) +
               " of the in-plane spread)";
    return 0;
  }
  return SolveWithOpenCv(problem, cv::SOLVEPNP_IPPE, poses, failure);
}

}  // namespace imav::pnp
