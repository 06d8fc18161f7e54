#include "imav_pnp/solvers/epnp.h"

#include "opencv_glue.h"

namespace imav::pnp {

int SolveEpnp(const PreparedProblem& problem, const PnpOptions&, std::vector<Pose>* poses, std::string* failure) {
  return SolveWithOpenCv(problem, cv::SOLVEPNP_EPNP, poses, failure);
}

}  // namespace imav::pnp
