// The generator's own readers of the stack's two configuration files: the camera_info YAML
// (src/imav_common/config/ardrone_front.yaml) and the arena (src/imav_common/config/arena.yaml).
// Written apart from imav_common's loaders on purpose: the imagery must not inherit a mistake of
// the code it tests, and a test compares the two readings (imav_detector's imagery test).
#pragma once

#include <Eigen/Core>
#include <array>
#include <stdexcept>
#include <string>
#include <vector>

namespace imav::imagery {

struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A pinhole camera with plumb_bob distortion (k1, k2, p1, p2, k3), OpenCV's pixel convention:
// (0, 0) is the centre of the top-left pixel.
struct CameraSpec {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  std::array<double, 5> dist{};  // k1 k2 p1 p2 k3
};

CameraSpec ReadCameraYaml(const std::string& path);
CameraSpec ParseCameraYaml(const std::string& text);
// The same lens seen through a sensor of another size (same field of view): the focal lengths
// scale by width / old width, and pixel centres map as (u + 0.5) * s - 0.5.
CameraSpec ScaleCamera(const CameraSpec& camera, int width, int height);

// One painted frame around an opening in the façade (world frame, ENU, metres).
struct FrameSpec {
  std::string id;                         // "door" or "window"
  double y0 = 0, y1 = 0, z0 = 0, z1 = 0;  // the opening: y from y0 to y1, z from z0 to z1
  double bar = 0;                         // width of the painted band
  bool left = false, top = false, right = false, bottom = false;  // painted sides, seen from outside (left = +y)
  Eigen::Vector3d colour{0, 0, 0};        // the nominal paint (linear reflectance, 0-1)
  // Outer corners: top-left, top-right, bottom-right, bottom-left seen from outside (x = façade).
  std::array<Eigen::Vector3d, 4> outer;
  // Inner corners (the opening's), same order: they tell an identity error from a poor corner.
  std::array<Eigen::Vector3d, 4> inner;
};

struct ArenaSpec {
  double facade_x = 0, house_y0 = 0, house_y1 = 0, house_x1 = 0, house_height = 0;
  double wall_thickness = 0;
  Eigen::Vector3d wall_colour{0, 0, 0}, interior_colour{0, 0, 0}, ground_colour{0, 0, 0}, sky_colour{0, 0, 0};
  std::vector<FrameSpec> frames;  // door first, then window
  const FrameSpec& Frame(const std::string& id) const;  // throws ConfigError
};

ArenaSpec ReadArenaYaml(const std::string& path);
ArenaSpec ParseArenaYaml(const std::string& text);

}  // namespace imav::imagery
