#include "imav_common/camera_model.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

namespace imav {
namespace {

[[noreturn]] void Fail(const std::string& what, const std::string& key, const std::string& problem) {
  throw CameraError(what + ": '" + key + "': " + problem);
}

std::vector<double> Numbers(const YAML::Node& node, const std::string& what, const std::string& key,
                            size_t count) {
  if (!node) Fail(what, key, "missing key");
  if (!node.IsSequence() || node.size() != count) {
    Fail(what, key, "must be a list of " + std::to_string(count) + " numbers");
  }
  std::vector<double> out;
  for (const auto& v : node) {
    double x = 0.0;
    try {
      x = v.as<double>();
    } catch (const YAML::Exception&) {
      Fail(what, key, "must hold numbers only");
    }
    if (!std::isfinite(x)) Fail(what, key, "must hold finite numbers");
    out.push_back(x);
  }
  return out;
}

YAML::Node LoadYaml(const std::string& text, const std::string& what) {
  try {
    YAML::Node root = YAML::Load(text);
    if (!root.IsMap()) throw CameraError(what + ": the file must be a YAML mapping");
    return root;
  } catch (const YAML::Exception& e) {
    throw CameraError(what + ": not valid YAML: " + e.what());
  }
}

std::string ReadFile(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw CameraError(what + ": cannot read file '" + path + "'");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

constexpr double kDegToRad = M_PI / 180.0;

}  // namespace

Eigen::Vector2d CameraModel::Distort(const Eigen::Vector2d& n) const {
  const double x = n.x(), y = n.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (D[0] + r2 * (D[1] + r2 * D[4]));
  return {x * radial + 2.0 * D[2] * x * y + D[3] * (r2 + 2.0 * x * x),
          y * radial + D[2] * (r2 + 2.0 * y * y) + 2.0 * D[3] * x * y};
}

Eigen::Matrix2d CameraModel::DistortJacobian(const Eigen::Vector2d& n) const {
  const double x = n.x(), y = n.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (D[0] + r2 * (D[1] + r2 * D[4]));
  const double dradial = D[0] + r2 * (2.0 * D[1] + 3.0 * r2 * D[4]);  // d radial / d r2
  Eigen::Matrix2d J;
  J(0, 0) = radial + 2.0 * x * x * dradial + 2.0 * D[2] * y + 6.0 * D[3] * x;
  J(0, 1) = 2.0 * x * y * dradial + 2.0 * D[2] * x + 2.0 * D[3] * y;
  J(1, 0) = J(0, 1);
  J(1, 1) = radial + 2.0 * y * y * dradial + 6.0 * D[2] * y + 2.0 * D[3] * x;
  return J;
}

bool CameraModel::Undistort(const Eigen::Vector2d& distorted, Eigen::Vector2d* undistorted) const {
  Eigen::Vector2d n = distorted;  // the distortion is mild near the centre: start from the input
  for (int it = 0; it < 50; ++it) {
    const Eigen::Matrix2d J = DistortJacobian(n);
    const Eigen::Vector2d residual = Distort(n) - distorted;
    if (std::abs(J.determinant()) < 1e-12) return false;
    const Eigen::Vector2d step = J.lu().solve(residual);
    n -= step;
    if (!n.allFinite()) return false;
    if (step.norm() < 1e-14) break;
  }
  if ((Distort(n) - distorted).norm() > 1e-10) return false;
  *undistorted = n;
  return true;
}

Eigen::Vector2d CameraModel::NormalisedToPixel(const Eigen::Vector2d& n) const {
  return {K(0, 0) * n.x() + K(0, 1) * n.y() + K(0, 2), K(1, 1) * n.y() + K(1, 2)};
}

Eigen::Vector2d CameraModel::PixelToNormalised(const Eigen::Vector2d& px) const {
  const double y = (px.y() - K(1, 2)) / K(1, 1);
  return {(px.x() - K(0, 2) - K(0, 1) * y) / K(0, 0), y};
}

bool CameraModel::Project(const Eigen::Vector3d& p, Eigen::Vector2d* px) const {
  if (!(p.z() > 0.0) || !p.allFinite()) return false;
  *px = NormalisedToPixel(Distort(p.head<2>() / p.z()));
  return true;
}

bool CameraModel::ProjectWithJacobian(const Eigen::Vector3d& p, Eigen::Vector2d* px,
                                      Eigen::Matrix<double, 2, 3>* J) const {
  if (!(p.z() > 0.0) || !p.allFinite()) return false;
  const double iz = 1.0 / p.z();
  const Eigen::Vector2d n(p.x() * iz, p.y() * iz);
  *px = NormalisedToPixel(Distort(n));
  if (J) {
    Eigen::Matrix2d Kp;  // d pixel / d distorted
    Kp << K(0, 0), K(0, 1), 0.0, K(1, 1);
    Eigen::Matrix<double, 2, 3> Jn;  // d n / d p
    Jn << iz, 0.0, -n.x() * iz, 0.0, iz, -n.y() * iz;
    *J = Kp * DistortJacobian(n) * Jn;
  }
  return true;
}

bool CameraModel::UndistortPixel(const Eigen::Vector2d& raw_px, Eigen::Vector2d* ideal_px) const {
  Eigen::Vector2d n;
  if (!Undistort(PixelToNormalised(raw_px), &n)) return false;
  *ideal_px = NormalisedToPixel(n);
  return true;
}

Eigen::Vector2d CameraModel::DistortPixel(const Eigen::Vector2d& ideal_px) const {
  return NormalisedToPixel(Distort(PixelToNormalised(ideal_px)));
}

bool CameraModel::InImage(const Eigen::Vector2d& px, double margin) const {
  return px.x() >= -0.5 + margin && px.y() >= -0.5 + margin && px.x() <= width - 0.5 - margin &&
         px.y() <= height - 0.5 - margin;
}

CameraModel ParseCameraInfoYaml(const std::string& yaml_text) {
  const std::string what = "camera_info";
  const YAML::Node root = LoadYaml(yaml_text, what);
  CameraModel cam;
  cam.name = root["camera_name"] ? root["camera_name"].as<std::string>("") : "";
  for (const char* key : {"image_width", "image_height"}) {
    if (!root[key]) Fail(what, key, "missing key");
    int v = 0;
    try {
      v = root[key].as<int>();
    } catch (const YAML::Exception&) {
      Fail(what, key, "must be an integer");
    }
    if (v <= 0) Fail(what, key, "must be positive");
    (std::string(key) == "image_width" ? cam.width : cam.height) = v;
  }
  if (!root["camera_matrix"]) Fail(what, "camera_matrix", "missing key");
  const auto k = Numbers(root["camera_matrix"]["data"], what, "camera_matrix.data", 9);
  cam.K = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(k.data());
  if (!(cam.K(0, 0) > 0.0) || !(cam.K(1, 1) > 0.0)) Fail(what, "camera_matrix.data", "focal lengths must be positive");
  if (cam.K(1, 0) != 0.0 || cam.K(2, 0) != 0.0 || cam.K(2, 1) != 0.0 || cam.K(2, 2) != 1.0) {
    Fail(what, "camera_matrix.data", "must be upper triangular with K[2][2] = 1");
  }
  const std::string model = root["distortion_model"] ? root["distortion_model"].as<std::string>("") : "";
  if (model != "plumb_bob") Fail(what, "distortion_model", "only plumb_bob is supported, got '" + model + "'");
  if (!root["distortion_coefficients"]) Fail(what, "distortion_coefficients", "missing key");
  const auto d = Numbers(root["distortion_coefficients"]["data"], what, "distortion_coefficients.data", 5);
  for (int i = 0; i < 5; ++i) cam.D[i] = d[i];
  return cam;
}

CameraModel LoadCameraInfoYaml(const std::string& path) {
  try {
    return ParseCameraInfoYaml(ReadFile(path, "camera_info"));
  } catch (const CameraError& e) {
    throw CameraError(path + ": " + e.what());
  }
}

Eigen::Matrix3d RotationFromRpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

CameraMount ParseCameraMount(const std::string& yaml_text) {
  const std::string what = "camera mount";
  const YAML::Node root = LoadYaml(yaml_text, what);
  const auto t = Numbers(root["translation"], what, "translation", 3);
  const auto rpy = Numbers(root["rpy_deg"], what, "rpy_deg", 3);
  const auto orpy = Numbers(root["optical_rpy_deg"], what, "optical_rpy_deg", 3);
  CameraMount m;
  m.base_to_camera_link.translation() = Eigen::Vector3d(t[0], t[1], t[2]);
  m.base_to_camera_link.linear() = RotationFromRpy(rpy[0] * kDegToRad, rpy[1] * kDegToRad, rpy[2] * kDegToRad);
  m.camera_link_to_optical.linear() =
      RotationFromRpy(orpy[0] * kDegToRad, orpy[1] * kDegToRad, orpy[2] * kDegToRad);
  return m;
}

CameraMount LoadCameraMount(const std::string& path) {
  try {
    return ParseCameraMount(ReadFile(path, "camera mount"));
  } catch (const CameraError& e) {
    throw CameraError(path + ": " + e.what());
  }
}

std::string CameraInfoYaml(const CameraModel& c) {
  std::ostringstream s;
  s.precision(17);
  const auto& k = c.K;
  s << "image_width: " << c.width << "\nimage_height: " << c.height << "\ncamera_name: " << c.name
    << "\ncamera_matrix:\n  rows: 3\n  cols: 3\n  data: [" << k(0, 0) << ", 0.0, " << k(0, 2) << ", 0.0, " << k(1, 1)
    << ", " << k(1, 2) << ", 0.0, 0.0, 1.0]\ndistortion_model: plumb_bob\ndistortion_coefficients:\n  rows: 1\n  cols: 5\n"
    << "  data: [" << c.D[0] << ", " << c.D[1] << ", " << c.D[2] << ", " << c.D[3] << ", " << c.D[4] << "]\n"
    << "rectification_matrix:\n  rows: 3\n  cols: 3\n  data: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]\n"
    << "projection_matrix:\n  rows: 3\n  cols: 4\n  data: [" << k(0, 0) << ", 0.0, " << k(0, 2) << ", 0.0, 0.0, "
    << k(1, 1) << ", " << k(1, 2) << ", 0.0, 0.0, 0.0, 1.0, 0.0]\n";
  return s.str();
}

}  // namespace imav
