#include "imav_pnp/solvers/iterative.h"

#include "opencv_glue.h"

namespace imav::pnp {

int SolveIterative(const PreparedProblem& problem, const PnpOptions&, std::vector<Pose>* poses, std::string* failure) {
  return SolveWithOpenCv(problem, cv::SOLVEPNP_ITERATIVE, poses, failure);
}

}  // namespace imav::pnp
