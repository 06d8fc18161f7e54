// Shared set-up of the renderer tests: the shared models, poses from a body pose, pixel access.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "imav_common/arena.h"
#include "imav_common/camera_model.h"
#include "imav_common/config_paths.h"
#include "imav_sim/renderer.h"

namespace imav::sim::test {

struct Models {
  Arena arena = LoadArena(DefaultArenaPath());
  CameraModel camera = LoadCameraInfoYaml(DefaultCameraInfoPath());
  CameraMount mount = LoadCameraMount(DefaultCameraMountPath());
};

// The optical frame in world for base_link at (x, y, z) with yaw, pitch, roll in degrees.
inline Eigen::Isometry3d OpticalInWorld(const Models& m, double x, double y, double z, double yaw_deg,
                                        double pitch_deg = 0.0, double roll_deg = 0.0) {
  constexpr double kDeg = M_PI / 180.0;
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translation() = Eigen::Vector3d(x, y, z);
  base.linear() = RotationFromRpy(roll_deg * kDeg, pitch_deg * kDeg, yaw_deg * kDeg);
  return base * m.mount.BaseToOptical();
}

struct Image {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;
  std::array<double, 3> At(int u, int v) const {
    const uint8_t* p = &rgb[3 * (static_cast<size_t>(v) * width + u)];
    return {double(p[0]), double(p[1]), double(p[2])};
  }
  // Opponent channels: red-green and blue-green contrast.
  double O1(int u, int v) const { auto c = At(u, v); return (c[0] - c[1]) / std::sqrt(2.0); }
  double O2(int u, int v) const { auto c = At(u, v); return (c[2] - c[1]) / std::sqrt(2.0); }
};

inline RenderSettings NoiseFree() {
  RenderSettings s;
  s.noise_sigma = 0.0;
  return s;
}

}  // namespace imav::sim::test
