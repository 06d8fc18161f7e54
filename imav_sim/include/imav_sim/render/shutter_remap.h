// The image-space camera effects: rolling shutter, motion blur, vignetting and a gain, made while
// the drawn pinhole view is remapped through the lens (DistortionMap), from one Draw per frame.
//
// Model. Row v of the image is exposed around its own time t_v = t_ref + RollingShutterRowOffset(v)
// (imav_common/camera_model.h: the rows' exposure mid-times spread evenly over the readout, the
// middle of the frame at the reference time t_ref, which is the image stamp and the drawn pose's
// instant). Over row v's exposure [t_v - e/2, t_v + e/2] the camera moves (ExposureMotion, the
// physics' poses), and each pixel averages the light of its ray at those times.
//
// The approximation. A ray of the camera at time t meets the scene where the ray of the drawn
// camera through H(t) * p does, for the homography that the camera's relative motion (R, t) and a
// plane (n, d) induce: H = K (R + t n^T / d) K^-1 in the pinhole view's K. It is exact for every
// point when the camera only rotates, and for points on the plane whatever the motion; other
// points are off by their parallax against it, t_perp * (1/depth - 1/d) * f pixels. The plane is
// the façade while the camera is in front of it and faces it (the door's and window's frames lie
// on it, so their corners and edges move exactly), otherwise infinitely far (rotation only). So
// every output pixel samples the drawn view (bilinear, positions to 1/64 pixel) at H(t) * p for
// its source point p, and the blur is the mean of N such samples at the midpoints of N equal
// parts of the exposure, N the smallest power of two at most max_taps that keeps the samples
// within a pixel of each other (the blur's length is found on a grid of 9 x 5 pixels). What the
// drawn view does not show (beyond its margin) is taken from its edge pixels. The light is then
// scaled by the gain and the vignetting, the noise added, rounded and clamped.
//
// Integer arithmetic throughout, as in DistortionMap (positions and weights from float maths that
// every x86-64 build rounds alike): one frame, one result, on every path.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <vector>

#include "imav_sim/render/distortion_map.h"
#include "imav_sim/renderer.h"

namespace imav::sim {

// A plane n . x = c in world coordinates (n unit).
struct ScenePlane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();
  double offset = 0.0;
};

// One frame's timing and motion.
struct ShutterFrame {
  Eigen::Isometry3d drawn = Eigen::Isometry3d::Identity();  // the pose the view was drawn from, at motion->reference_time
  const ExposureMotion* motion = nullptr;                   // null: still
  std::optional<ScenePlane> plane;                          // whose parallax the warp follows; none: infinitely far
  double readout = 0.0;                                     // s (RenderSettings::rolling_shutter_readout)
  double exposure = 0.0;                                    // s over which to blur; 0: no blur
  int max_taps = 8;                                         // 1, 2, 4 or 8
};

class ShutterRemap {
 public:
  static constexpr int kGainBits = 12;   // per-pixel gains are fixed point with 12 fractional bits
  static constexpr int kMaxGain = 16383; // below 4.0: keeps every product inside int32

  explicit ShutterRemap(const DistortionMap* map) : map_(map) {}

  // The samples of `frame`: per row and sample along the blur the homography (each pixel's tap is
  // computed from it in Apply). Returns the number of samples per pixel.
  int Plan(const ShutterFrame& frame);
  int Taps() const { return taps_; }

  // The image: the mean of the planned samples of `pinhole_rgba` (as DistortionMap::Apply takes
  // it), times gains[i] / 2^kGainBits at output pixel i, plus the noise, rounded and clamped, into
  // `rgb`. The same bytes on every path (kSsse3 runs the scalar one).
  void Apply(const uint8_t* pinhole_rgba, const uint16_t* gains, const SensorNoise* noise, uint64_t noise_seed,
             uint8_t* rgb) const {
    Apply(pinhole_rgba, gains, noise, noise_seed, rgb, DistortionMap::BestPath());
  }
  void Apply(const uint8_t* pinhole_rgba, const uint16_t* gains, const SensorNoise* noise, uint64_t noise_seed,
             uint8_t* rgb, RemapPath path) const;

  // Where sample `k` of output pixel (u, v) is taken, in pinhole pixels (for tests).
  Eigen::Vector2d Sample(int k, int u, int v) const;
  // The homography of row v, sample k (pinhole pixels at that time -> the drawn view's), for tests.
  const Eigen::Matrix3d& RowHomography(int k, int v) const { return homographies_[static_cast<size_t>(k) * map_->height() + v]; }

 private:
  const DistortionMap* map_;
  int taps_ = 0;
  std::vector<Eigen::Matrix3d> homographies_;
  std::vector<float> rows_;  // the same as floats, 9 per row and sample
};

// The same in normalised coordinates (K = identity).
Eigen::Matrix3d MotionHomography(const Eigen::Isometry3d& drawn, const Eigen::Isometry3d& at,
                                 const std::optional<ScenePlane>& plane);
// The homography H(t) of the header for the relative motion of the camera from `drawn` to `at`
// (both optical in world), in the view's pinhole pixels.
Eigen::Matrix3d MotionHomography(const PinholeView& view, const Eigen::Isometry3d& drawn, const Eigen::Isometry3d& at,
                                 const std::optional<ScenePlane>& plane);

// The relative light at every pixel of `camera`'s image: 1 - vignetting * (r / r_max)^2, r the
// distance from the principal point and r_max that of the farthest image corner.
std::vector<float> VignettingProfile(const CameraModel& camera, double vignetting);

// gains[i] = vignette[i] * gain (or gain alone, for an empty profile), in fixed point, clamped
// to [0, kMaxGain].
void MakeGains(const std::vector<float>& vignette, double gain, size_t pixels, std::vector<uint16_t>* gains);

}  // namespace imav::sim
