// Synthetic PnP problems with known truth, for tests and benchmarks (seeded, reproducible).
//
// - Li's planar protocol (Li, Xu, Xie 2012): f = 800, 640 x 480, object points uniform in
//   [-2, 2]^2 on z = 0, a uniformly random rotation, t = (U(-0.5, 0.5), U(-0.5, 0.5), U(4, 12)).
// - The arena's façade: the window's (4 points) or the door's and the window's (8 points) outer
//   corners from arena.yaml, seen by the AR.Drone front camera (K from ardrone_front.yaml) from
//   about `distance` metres in front of the façade at 1-2 m height, aimed at the landmarks'
//   centre with a few degrees of jitter; every corner inside the image.
// - A general planar target: n points in a square of side `size`, tilted, placed `offset` from the
//   world origin, seen from `distance` at up to 50 deg obliquity.
// Image noise: N(0, sigma^2) per pixel coordinate, added after distortion.
#pragma once

#include <random>

#include "imav_common/arena.h"
#include "imav_common/camera_model.h"
#include "imav_pnp/pnp.h"

namespace imav::pnp {

struct SyntheticCase {
  PnpProblem problem;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // truth, x_cam = R X + t
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
};

Eigen::Matrix3d RandomRotation(std::mt19937_64& rng);

// Projects problem.object_points with the true pose and adds the noise; false if a point is
// behind the camera.
bool MakeImagePoints(SyntheticCase* c, double sigma_px, std::mt19937_64& rng);

SyntheticCase LiPlanarCase(int n, double sigma_px, std::mt19937_64& rng);

// num_points 4 (window) or 8 (door and window). dist is taken from the camera.
SyntheticCase FacadeCase(const Arena& arena, const CameraModel& camera, int num_points, double distance,
                         double sigma_px, std::mt19937_64& rng);

SyntheticCase PlanarTargetCase(int n, double size, double distance, const Eigen::Vector3d& offset,
                               double sigma_px, std::mt19937_64& rng);

}  // namespace imav::pnp
