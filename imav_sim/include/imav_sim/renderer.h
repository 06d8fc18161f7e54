// The front camera's image generator: the one small interface the simulator renders through
// (OSMesa today; Mesa removed OSMesa in 25.1, so a successor only has to implement this).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "imav_common/arena.h"
#include "imav_common/camera_model.h"

namespace imav::sim {

// An object that is red or blue but is not a frame: for negative tests and robustness.
struct Distractor {
  Eigen::Vector3d min, max;   // axis-aligned box in world
  Eigen::Vector3d colour;     // linear RGB in [0, 1]
};

struct RenderSettings {
  double ambient = 0.55;                       // ambient light, fraction of full
  Eigen::Vector3d sun_direction{-0.4, 0.3, -0.85};  // direction the light travels, world
  double sun = 0.45;                           // directional light, fraction of full
  double exposure = 1.0;                       // gain on the final image
  double noise_sigma = 2.0;                    // sensor noise, grey levels (0-255), Gaussian
  int motion_blur_samples = 1;                 // >1: average of sub-frames over the exposure
  double exposure_time = 0.0;                  // seconds the shutter is open (with blur)
  std::vector<Distractor> distractors;
  // Image-space camera effects, made in Develop from the drawn view (render/shutter_remap.h);
  // with all of them off Develop makes the very image it always made.
  double rolling_shutter_readout = 0.0;  // s from the first row's exposure mid-time to the last's; 0: global shutter
  bool image_motion_blur = false;        // each pixel averages its scene point's path over exposure_time
  int image_motion_blur_max_taps = 8;    // samples along the path per pixel at most: 1, 2, 4 or 8
  double vignetting = 0.0;               // share of the light lost at the image's farthest corner, [0, 1)
};

// The camera's path over one frame's exposures, for the rolling shutter and the image motion
// blur: its optical poses (p_world = pose * p_optical) at even steps of time.
struct ExposureMotion {
  double reference_time = 0.0;  // the instant of the drawn pose (the image stamp)
  double start = 0.0;           // the time of poses[0], s
  double step = 0.0;            // s between poses
  std::vector<Eigen::Isometry3d> poses;
  // The pose at `t`: translation linear and rotation by slerp between the two poses around it,
  // the end poses outside them.
  Eigen::Isometry3d At(double t) const {
    if (poses.size() < 2 || !(step > 0)) return poses.empty() ? Eigen::Isometry3d::Identity() : poses.front();
    const double x = std::clamp((t - start) / step, 0.0, static_cast<double>(poses.size() - 1));
    const size_t i = std::min(static_cast<size_t>(x), poses.size() - 2);
    const double f = x - static_cast<double>(i);
    Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
    out.linear() = Eigen::Quaterniond(poses[i].linear())
                       .slerp(f, Eigen::Quaterniond(poses[i + 1].linear()))
                       .toRotationMatrix();
    out.translation() = (1 - f) * poses[i].translation() + f * poses[i + 1].translation();
    return out;
  }
};

// What Develop needs per frame beyond the settings.
struct FrameEffects {
  const ExposureMotion* motion = nullptr;  // rolling shutter and image motion blur; null: the camera stood still
  double gain = 1.0;                       // the auto-exposure's gain on the light, in (0, 4)
};

// Poses: p_world = optical_in_world * p_optical (optical frame: z forward, x right, y down).
class Renderer {
 public:
  virtual ~Renderer() = default;
  // Renders one rgb8 image, rows top-down, width*height*3 bytes, into `rgb` (resized).
  // With motion blur, the optical frame moves linearly and rotates over the exposure from
  // `optical_in_world_start` to `optical_in_world` (pass the same pose for none).
  // `noise_seed` makes the sensor noise reproducible. False with a reason in `error`.
  // Draw, then Develop.
  bool Render(const Eigen::Isometry3d& optical_in_world, const Eigen::Isometry3d& optical_in_world_start,
              const RenderSettings& settings, uint64_t noise_seed, std::vector<uint8_t>* rgb, std::string* error);

  // Render's two halves, for a caller that finishes images on another thread. Draw renders the
  // view into one of two buffers and names it in `slot` (false with a reason in `error`); Develop
  // applies the lens distortion and the sensor noise to a drawn slot, with the settings Draw was
  // given. The second Draw after the one that filled a slot overwrites it, so its Develop may run
  // on another thread while the next Draw runs, and must be over before the Draw after that;
  // Develop calls must not overlap each other.
  virtual bool Draw(const Eigen::Isometry3d& optical_in_world, const Eigen::Isometry3d& optical_in_world_start,
                    const RenderSettings& settings, int* slot, std::string* error) = 0;
  // With `effects` (FrameEffects) and the settings' image-space effects: each output row sampled
  // where the camera's motion carries its rays at that row's time (rolling shutter) and averaged
  // over the exposure (motion blur), the light scaled by the vignetting and the gain, before the
  // noise. Without any of them it is the image the plain Develop makes, to the bit.
  virtual void Develop(int slot, const RenderSettings& settings, const FrameEffects& effects, uint64_t noise_seed,
                       std::vector<uint8_t>* rgb) = 0;
  void Develop(int slot, const RenderSettings& settings, uint64_t noise_seed, std::vector<uint8_t>* rgb) {
    Develop(slot, settings, FrameEffects{}, noise_seed, rgb);
  }
};

// Options fixed when a renderer is made.
struct RendererOptions {
  // Pixels drawn beyond the pinhole view the lens needs on every side, for the rolling shutter
  // and the image motion blur to sample from (RenderMargin); 0 for neither. Beyond it the view's
  // edge pixels repeat.
  int margin = 0;
};

// The margin that the rolling shutter and image motion blur of `settings` need for rotations up
// to `max_rate` rad/s over half their window (the readout plus the exposure), at focal length
// `focal` pixels, plus two pixels; 0 when both are off. At most 64.
int RenderMargin(const RenderSettings& settings, double focal, double max_rate = 1.5);

// The OSMesa renderer for `arena` seen through `camera` (its distortion applied to the image).
// Returns null with a reason in `error` when no context can be created or the camera is unusable.
// Pixels are 255 x linear radiance (albedo x (ambient + sun x cosine) x exposure; no gamma). The
// door and window frames have exactly anti-aliased edges (corners within 0.2 px of
// CameraModel::Project); other edges are not anti-aliased. Set GALLIUM_DRIVER=llvmpipe (the
// default it sets when unset) for reproducible pixels. An instance is not for concurrent use.
std::unique_ptr<Renderer> MakeOsMesaRenderer(const Arena& arena, const CameraModel& camera, std::string* error);
std::unique_ptr<Renderer> MakeOsMesaRenderer(const Arena& arena, const CameraModel& camera, const RendererOptions& options,
                                             std::string* error);

}  // namespace imav::sim
