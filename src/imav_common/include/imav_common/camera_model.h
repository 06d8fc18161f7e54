// The AR.Drone 2.0 front camera: a pinhole with plumb_bob distortion, read from a ROS
// camera_info YAML (config/ardrone_front.yaml), and its mounting on the body.
//
// Pixels: u right, v down, (0, 0) at the centre of the top-left pixel (the ROS/OpenCV convention).
// Normalised coordinates: x = X/Z, y = Y/Z in the optical frame (z forward, x right, y down).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <stdexcept>
#include <string>

namespace imav {

class CameraError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct CameraModel {
  std::string name;
  int width = 0;
  int height = 0;
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  std::array<double, 5> D{};  // k1, k2, p1, p2, k3 (OpenCV / ROS plumb_bob order)

  // Lens distortion on normalised coordinates (the plumb_bob model).
  Eigen::Vector2d Distort(const Eigen::Vector2d& undistorted) const;
  // d Distort / d undistorted (2x2) at the given point.
  Eigen::Matrix2d DistortJacobian(const Eigen::Vector2d& undistorted) const;
  // Its inverse by Newton's method; accurate to ~1e-12 inside the image. False if it did not
  // converge (far outside the field of view, where the polynomial folds back).
  bool Undistort(const Eigen::Vector2d& distorted, Eigen::Vector2d* undistorted) const;

  Eigen::Vector2d NormalisedToPixel(const Eigen::Vector2d& n) const;
  Eigen::Vector2d PixelToNormalised(const Eigen::Vector2d& px) const;

  // A point in the optical frame to a (distorted) pixel. False when it is behind the camera.
  bool Project(const Eigen::Vector3d& p_optical, Eigen::Vector2d* px) const;
  // The same with, if J is given, d pixel / d p_optical (2x3). The pixel is Project's but for
  // rounding (x / z is taken as x * (1 / z), which the Jacobian needs anyway).
  bool ProjectWithJacobian(const Eigen::Vector3d& p_optical, Eigen::Vector2d* px,
                           Eigen::Matrix<double, 2, 3>* J = nullptr) const;
  // A raw pixel to the pixel it would be without distortion, with the same K.
  bool UndistortPixel(const Eigen::Vector2d& raw_px, Eigen::Vector2d* ideal_px) const;
  Eigen::Vector2d DistortPixel(const Eigen::Vector2d& ideal_px) const;

  bool InImage(const Eigen::Vector2d& px, double margin = 0.0) const;
};

// A rolling shutter's timing: row v (0 at the top, fractional rows allowed) of an image `height`
// rows high is exposed around stamp + RollingShutterRowOffset(v, height, readout): the rows'
// exposure mid-times spread evenly over `readout` seconds, the first row's readout / 2 before the
// stamp and the last row's readout / 2 after it, so the stamp is the frame's middle instant (the
// simulator stamps its images so, imav_sim/README.md). A corner seen at pixel row v was seen at
// that time. 0 for a global shutter (readout 0).
inline double RollingShutterRowOffset(double v, int height, double readout) {
  return height > 1 ? (v / (height - 1) - 0.5) * readout : 0.0;
}

// Parses a camera_info YAML as camera_calibration_parsers writes it. Throws CameraError naming the
// key and the problem.
CameraModel ParseCameraInfoYaml(const std::string& yaml_text);
CameraModel LoadCameraInfoYaml(const std::string& path);
// The model as a camera_info YAML in that layout (what ParseCameraInfoYaml reads back exactly).
std::string CameraInfoYaml(const CameraModel& camera);

// The camera on the body: base_link -> front_camera_link -> front_camera_optical (names.h).
struct CameraMount {
  Eigen::Isometry3d base_to_camera_link = Eigen::Isometry3d::Identity();  // p_base = T * p_link
  Eigen::Isometry3d camera_link_to_optical = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d BaseToOptical() const { return base_to_camera_link * camera_link_to_optical; }
};

CameraMount ParseCameraMount(const std::string& yaml_text);
CameraMount LoadCameraMount(const std::string& path);

// Roll-pitch-yaw (radians, fixed axes x-y-z, as URDF and tf) to a rotation.
Eigen::Matrix3d RotationFromRpy(double roll, double pitch, double yaw);

}  // namespace imav
