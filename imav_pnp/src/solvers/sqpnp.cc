#include "imav_pnp/solvers/sqpnp.h"

#include "opencv_glue.h"

namespace imav::pnp {

int SolveSqpnp(const PreparedProblem& problem, const PnpOptions&, std::vector<Pose>* poses, std::string* failure) {
  return SolveWithOpenCv(problem, cv::SOLVEPNP_SQPNP, poses, failure);
}

}  // namespace imav::pnp
