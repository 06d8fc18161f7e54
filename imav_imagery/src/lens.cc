#include "imav_imagery/lens.h"

#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

namespace imav::imagery {

CameraPose LookAt(const Eigen::Vector3d& position, const Eigen::Vector3d& target, double yaw_deg, double pitch_deg,
                  double roll_deg) {
  constexpr double kDeg = M_PI / 180.0;
  const Eigen::Vector3d z = (target - position).normalized();
  Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ());
  if (x.norm() < 1e-9) x = Eigen::Vector3d::UnitY();
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d R;
  R.col(0) = x, R.col(1) = y, R.col(2) = z;
  // Turn right about the camera's y (down) axis, up about its x axis, then roll about z.
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(yaw_deg * kDeg, Eigen::Vector3d::UnitY()).toRotationMatrix() *
                               Eigen::AngleAxisd(pitch_deg * kDeg, Eigen::Vector3d::UnitX()).toRotationMatrix() *
                               Eigen::AngleAxisd(roll_deg * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  CameraPose p;
  p.R_world_cam = R * turn;
  p.position = position;
  return p;
}

Lens::Lens(const CameraSpec& spec) : spec_(spec) {}

Eigen::Vector2d Lens::Distort(const Eigen::Vector2d& xy) const {
  const double x = xy.x(), y = xy.y();
  const auto& d = spec_.dist;  // k1 k2 p1 p2 k3
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (d[0] + r2 * (d[1] + r2 * d[4]));
  const double xd = x * radial + 2.0 * d[2] * x * y + d[3] * (r2 + 2.0 * x * x);
  const double yd = y * radial + d[2] * (r2 + 2.0 * y * y) + 2.0 * d[3] * x * y;
  return {spec_.fx * xd + spec_.cx, spec_.fy * yd + spec_.cy};
}

bool Lens::Undistort(const Eigen::Vector2d& uv, Eigen::Vector2d* xy) const {
  const Eigen::Vector2d target((uv.x() - spec_.cx) / spec_.fx, (uv.y() - spec_.cy) / spec_.fy);
  Eigen::Vector2d p = target;
  for (int it = 0; it < 50; ++it) {
    const Eigen::Vector2d f = Distort(p);
    const Eigen::Vector2d r((f.x() - uv.x()) / spec_.fx, (f.y() - uv.y()) / spec_.fy);
    if (r.norm() * spec_.fx < 1e-10) {
      *xy = p;
      return true;
    }
    // The Jacobian of the normalised distortion, differentiated by hand.
    const auto& d = spec_.dist;
    const double x = p.x(), y = p.y(), r2 = x * x + y * y;
    const double radial = 1.0 + r2 * (d[0] + r2 * (d[1] + r2 * d[4]));
    const double dradial = d[0] + r2 * (2.0 * d[1] + 3.0 * r2 * d[4]);  // d radial / d r2
    Eigen::Matrix2d J;
    J(0, 0) = radial + 2.0 * x * x * dradial + 2.0 * d[2] * y + 6.0 * d[3] * x;
    J(0, 1) = 2.0 * x * y * dradial + 2.0 * d[2] * x + 2.0 * d[3] * y;
    J(1, 0) = 2.0 * x * y * dradial + 2.0 * d[2] * x + 2.0 * d[3] * y;
    J(1, 1) = radial + 2.0 * y * y * dradial + 6.0 * d[2] * y + 2.0 * d[3] * x;
    if (std::abs(J.determinant()) < 1e-6) return false;
    p -= J.inverse() * r;
    if (!p.allFinite() || p.norm() > 10.0) return false;
  }
  return false;
}

std::vector<Eigen::Vector2d> Lens::ProjectWithOpenCv(const CameraPose& pose, const std::vector<Eigen::Vector3d>& world) const {
  const Eigen::Matrix3d R_cam_world = pose.R_world_cam.transpose();
  const Eigen::Vector3d t = -R_cam_world * pose.position;
  cv::Matx33d Rm;
  cv::eigen2cv(R_cam_world, Rm);
  cv::Vec3d rvec, tvec(t.x(), t.y(), t.z());
  cv::Rodrigues(Rm, rvec);
  const cv::Matx33d K(spec_.fx, 0, spec_.cx, 0, spec_.fy, spec_.cy, 0, 0, 1);
  const std::vector<double> D(spec_.dist.begin(), spec_.dist.end());
  std::vector<cv::Point3d> obj;
  for (const auto& p : world) obj.emplace_back(p.x(), p.y(), p.z());
  std::vector<cv::Point2d> img;
  std::vector<Eigen::Vector2d> out(world.size(), Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN()));
  if (obj.empty()) return out;
  cv::projectPoints(obj, rvec, tvec, K, D, img);
  for (size_t i = 0; i < world.size(); ++i) {
    if ((R_cam_world * world[i] + t).z() > 1e-3) out[i] = Eigen::Vector2d(img[i].x, img[i].y);
  }
  return out;
}

}  // namespace imav::imagery
