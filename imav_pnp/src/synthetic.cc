#include "imav_pnp/synthetic.h"

#include <Eigen/Geometry>
#include <stdexcept>

#include "imav_common/so3.h"
#include "imav_pnp/projection.h"

namespace imav::pnp {
namespace {

double Uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

// A camera at C looking at target, with `up` roughly up in the image: x_cam = R X + t.
void LookAt(const Eigen::Vector3d& C, const Eigen::Vector3d& target, const Eigen::Vector3d& up, Eigen::Matrix3d* R,
            Eigen::Vector3d* t) {
  const Eigen::Vector3d z = (target - C).normalized();
  const Eigen::Vector3d x = z.cross(up).normalized();  // optical x right, y down
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d R_wc;
  R_wc << x, y, z;
  *R = R_wc.transpose();
  *t = -*R * C;
}

}  // namespace

Eigen::Matrix3d RandomRotation(std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::Quaterniond q(normal(rng), normal(rng), normal(rng), normal(rng));
  return q.normalized().toRotationMatrix();
}

bool MakeImagePoints(SyntheticCase* c, double sigma_px, std::mt19937_64& rng) {
  std::normal_distribution<double> noise(0.0, 1.0);
  c->problem.image_points.clear();
  const CameraModel camera = LensOf(c->problem.K, c->problem.dist);
  for (const auto& X : c->problem.object_points) {
    Eigen::Vector2d px;
    if (!camera.ProjectWithJacobian(c->R * X + c->t, &px)) return false;
    const double nx = noise(rng), ny = noise(rng);
    c->problem.image_points.push_back(px + sigma_px * Eigen::Vector2d(nx, ny));
  }
  return true;
}

SyntheticCase LiPlanarCase(int n, double sigma_px, std::mt19937_64& rng) {
  SyntheticCase c;
  c.problem.K << 800.0, 0.0, 320.0, 0.0, 800.0, 240.0, 0.0, 0.0, 1.0;
  for (int j = 0; j < n; ++j) c.problem.object_points.emplace_back(Uniform(rng, -2, 2), Uniform(rng, -2, 2), 0.0);
  c.R = RandomRotation(rng);
  c.t << Uniform(rng, -0.5, 0.5), Uniform(rng, -0.5, 0.5), Uniform(rng, 4.0, 12.0);
  MakeImagePoints(&c, sigma_px, rng);  // always in front: |R X| <= 2.83 < 4 <= t_z
  return c;
}

SyntheticCase FacadeCase(const Arena& arena, const CameraModel& camera, int num_points, double distance,
                         double sigma_px, std::mt19937_64& rng) {
  if (num_points != 4 && num_points != 8) throw std::invalid_argument("FacadeCase: 4 or 8 points");
  SyntheticCase c;
  c.problem.K = camera.K;
  c.problem.dist = camera.D;
  std::vector<const Landmark*> used{&arena.window};
  if (num_points == 8) used.insert(used.begin(), &arena.door);
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const Landmark* l : used) {
    for (const auto& X : l->outer_corners) {
      c.problem.object_points.push_back(X);
      centre += X / num_points;
    }
  }
  for (int attempt = 0; attempt < 1000; ++attempt) {
    const Eigen::Vector3d C(arena.FacadeX() - distance + Uniform(rng, -1.0, 1.0), centre.y() + Uniform(rng, -0.5, 0.5),
                            Uniform(rng, 1.0, 2.0));
    const Eigen::Vector3d jitter(Uniform(rng, -1, 1), Uniform(rng, -1, 1), Uniform(rng, -1, 1));
    LookAt(C, centre, Eigen::Vector3d::UnitZ(), &c.R, &c.t);
    c.R = Exp(jitter * (3.0 * M_PI / 180.0)) * c.R;  // a few degrees off the landmarks' centre
    c.t = -c.R * C;
    if (!MakeImagePoints(&c, sigma_px, rng)) continue;
    bool inside = true;
    for (const auto& px : c.problem.image_points) inside = inside && camera.InImage(px, 2.0);
    if (inside) return c;
  }
  throw std::runtime_error("FacadeCase: no view with every corner in the image");
}

SyntheticCase PlanarTargetCase(int n, double size, double distance, const Eigen::Vector3d& offset,
                               double sigma_px, std::mt19937_64& rng) {
  SyntheticCase c;
  c.problem.K << 600.0, 0.0, 320.0, 0.0, 600.0, 240.0, 0.0, 0.0, 1.0;
  const Eigen::Matrix3d plane = RandomRotation(rng);
  for (int j = 0; j < n; ++j) {
    const Eigen::Vector3d local(Uniform(rng, -0.5, 0.5) * size, Uniform(rng, -0.5, 0.5) * size, 0.0);
    c.problem.object_points.push_back(offset + plane * local);
  }
  // View direction within 50 deg of the plane normal, from either side.
  const double tilt = Uniform(rng, 0.0, 50.0) * M_PI / 180.0, azimuth = Uniform(rng, 0.0, 2.0 * M_PI);
  const Eigen::Vector3d dir_local(std::sin(tilt) * std::cos(azimuth), std::sin(tilt) * std::sin(azimuth),
                                  std::cos(tilt) * (Uniform(rng, 0, 1) < 0.5 ? -1.0 : 1.0));
  const Eigen::Vector3d C = offset + plane * (distance * dir_local);
  // The local y axis is never along the view (|dir_local.y| <= sin 50 deg): use it as image up.
  LookAt(C, offset, plane * Eigen::Vector3d::UnitY(), &c.R, &c.t);
  MakeImagePoints(&c, sigma_px, rng);
  return c;
}

}  // namespace imav::pnp
