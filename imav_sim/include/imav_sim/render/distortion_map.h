// The lens distortion as a look-up: the renderer draws an ideal pinhole view, larger than the
// camera's, and every output pixel samples it where CameraModel::Undistort sends it.
//
// Pixel convention everywhere here: (0, 0) is the centre of the top-left pixel (ROS/OpenCV).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "imav_common/camera_model.h"
#include "imav_sim/render/sensor_noise.h"

namespace imav::sim {

// An ideal pinhole camera: u = fx * x / z + cx, v = fy * y / z + cy in the optical frame.
struct PinholeView {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
};

// OpenGL clip coordinates from the optical frame (z forward, x right, y down) for `view`, with the
// window's pixel centres at +0.5 and its rows bottom-up as GL has them, so that a point projecting
// to pinhole pixel (u, v) is rasterised at GL window (u + 0.5, height - 0.5 - v). Reversed depth for
// a [0, 1] clip range (glClipControl GL_ZERO_TO_ONE): depth = near / z, so 1 at `near`, 0 at infinity.
Eigen::Matrix4d OpticalToClip(const PinholeView& view, double near);

// Where one output pixel samples: the upper-left texel and the bilinear weights, in 1/64 pixel
// (DistortionMap::kWeightBits): positions to 1/128 pixel, and byte-sized weights laid out as the
// SIMD paths broadcast them (pmaddubsw pairs for the rows, zero-extended words for the columns).
struct DistortionMapTap {
  uint32_t offset;        // byte offset of the upper-left source texel in the bottom-up RGBA buffer
  uint8_t vertical[2];    // weights of the upper and the lower texel row, summing to 64
  uint8_t horizontal[2];  // weights of the left and the right texel column, summing to 64
};

// The remap's implementations, each giving the same bytes as kScalar (the reference) for the same
// input and seed: kSsse3 two pixels at a time (the build's baseline), kAvx2 eight.
// DistortionMap::Apply runs the fastest one this CPU has.
enum class RemapPath { kScalar, kSsse3, kAvx2 };

class DistortionMap {
 public:
  // The map for `camera`: the pinhole view covers the source point of every output pixel with a
  // one-pixel margin, and `margin` pixels more on every side (room for the image-space camera
  // effects to sample beyond the still view: shutter_remap.h), at `scale` times the camera's focal
  // lengths. False with a reason when the distortion cannot be inverted over the image or the
  // sizes are unusable.
  static bool Build(const CameraModel& camera, double scale, DistortionMap* map, std::string* error,
                    int margin = 0);

  const PinholeView& pinhole() const { return pinhole_; }
  int width() const { return width_; }
  int height() const { return height_; }

  // Bilinear samples of `pinhole_rgba` (pinhole().width x height() RGBA8, rows bottom-up as
  // glReadPixels returns them) at every output pixel's source point, plus `noise` (may be null;
  // output pixel k, row-major, takes pixel k % kRunPixels of noise->Run(noise_seed, k / kRunPixels)),
  // rounded and clamped, into `rgb` (width() x height() x 3, rows top-down). Integer arithmetic
  // throughout (6 fractional bits after the vertical blend, 12, the noise's, after the horizontal
  // one), so every build gives the same bytes.
  void Apply(const uint8_t* pinhole_rgba, const SensorNoise* noise, uint64_t noise_seed, uint8_t* rgb) const {
    Apply(pinhole_rgba, noise, noise_seed, rgb, BestPath());
  }
  // The same with a chosen implementation (for tests and benchmarks); one this CPU does not run
  // falls back to kScalar.
  void Apply(const uint8_t* pinhole_rgba, const SensorNoise* noise, uint64_t noise_seed, uint8_t* rgb,
             RemapPath path) const;

  // Whether this CPU runs `path`, and the fastest path it runs (looked up once).
  static bool Supported(RemapPath path);
  static RemapPath BestPath();

  // Where output pixel (u, v) samples the pinhole view, in pinhole pixels (for tests).
  Eigen::Vector2d Source(int u, int v) const;
  // The same for every output pixel, unquantised, in pinhole pixels, row-major: u and v apart.
  const std::vector<float>& SourceU() const { return source_u_; }
  const std::vector<float>& SourceV() const { return source_v_; }

  static constexpr int kWeightBits = 6;

 private:
  using Tap = DistortionMapTap;

  int width_ = 0, height_ = 0;
  PinholeView pinhole_;
  std::vector<Tap> taps_;
  std::vector<float> source_u_, source_v_;
};

}  // namespace imav::sim
