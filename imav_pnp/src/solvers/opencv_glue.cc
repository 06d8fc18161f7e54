#include "opencv_glue.h"

#include <opencv2/core/eigen.hpp>

namespace imav::pnp {

int SolveWithOpenCv(const PreparedProblem& p, cv::SolvePnPMethod flag, std::vector<Pose>* poses,
                    std::string* failure) {
  poses->clear();
  std::vector<cv::Point3d> object(p.n);
  std::vector<cv::Point2d> image(p.n);
  for (int j = 0; j < p.n; ++j) {
    object[j] = {p.object_local(0, j), p.object_local(1, j), p.object_local(2, j)};
    image[j] = {p.ideal_px(0, j), p.ideal_px(1, j)};
  }
  cv::Mat K;
  cv::eigen2cv(p.camera.K, K);
  std::vector<cv::Mat> rvecs, tvecs;
  try {
    cv::solvePnPGeneric(object, image, K, cv::noArray(), rvecs, tvecs, false, flag);
  } catch (const cv::Exception& e) {
    *failure = std::string("OpenCV refused the problem: ") + e.err;
    return 0;
  }
  for (size_t k = 0; k < rvecs.size(); ++k) {
    cv::Mat R_cv;
    cv::Rodrigues(rvecs[k], R_cv);
    Pose pose;
    Eigen::Matrix3d R;
    Eigen::Vector3d t;
    cv::cv2eigen(R_cv, R);
    cv::cv2eigen(tvecs[k], t);
    pose.R = R;
    pose.t = t;
    poses->push_back(pose);
  }
  if (poses->empty()) *failure = "OpenCV found no solution";
  return static_cast<int>(poses->size());
}

}  // namespace imav::pnp
