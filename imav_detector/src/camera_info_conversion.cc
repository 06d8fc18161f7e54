#include "imav_detector/camera_info_conversion.h"

#include <cmath>

namespace imav::detector {

bool CameraModelFromInfo(const sensor_msgs::CameraInfo& info, CameraModel* camera, std::string* error) {
  if (info.width == 0 || info.height == 0) {
    *error = "camera_info has image size " + std::to_string(info.width) + "x" + std::to_string(info.height);
    return false;
  }
  for (const double k : info.K) {
    if (!std::isfinite(k)) {
      *error = "camera_info K holds a non-finite number";
      return false;
    }
  }
  if (!(info.K[0] > 0.0) || !(info.K[4] > 0.0) || info.K[3] != 0.0 || info.K[6] != 0.0 || info.K[7] != 0.0 ||
      info.K[8] != 1.0) {
    *error = "camera_info K is not a camera matrix (positive fx, fy; last row 0 0 1)";
    return false;
  }
  const bool no_distortion = info.D.empty() && (info.distortion_model.empty() || info.distortion_model == "plumb_bob");
  if (!no_distortion && (info.distortion_model != "plumb_bob" || info.D.size() != 5)) {
    *error = "camera_info distortion '" + info.distortion_model + "' with " + std::to_string(info.D.size()) +
             " coefficients: only plumb_bob with 5 is supported";
    return false;
  }
  CameraModel c;
  c.name = "camera_info";
  c.width = static_cast<int>(info.width);
  c.height = static_cast<int>(info.height);
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k) c.K(r, k) = info.K[3 * r + k];
  }
  for (size_t i = 0; i < info.D.size(); ++i) {
    if (!std::isfinite(info.D[i])) {
      *error = "camera_info D holds a non-finite number";
      return false;
    }
    c.D[i] = info.D[i];
  }
  *camera = c;
  return true;
}

}  // namespace imav::detector
