// The front camera's image generator: the one small interface the simulator renders through
// (OSMesa today; Mesa removed OSMesa in 25.1, so a successor only has to implement this).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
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
  virtual void Develop(int slot, const RenderSettings& settings, uint64_t noise_seed, std::vector<uint8_t>* rgb) = 0;
};

// The OSMesa renderer for `arena` seen through `camera` (its distortion applied to the image).
// Returns null with a reason in `error` when no context can be created or the camera is unusable.
// Pixels are 255 x linear radiance (albedo x (ambient + sun x cosine) x exposure; no gamma). The
// door and window frames have exactly anti-aliased edges (corners within 0.2 px of
// CameraModel::Project); other edges are not anti-aliased. Set GALLIUM_DRIVER=llvmpipe (the
// default it sets when unset) for reproducible pixels. An instance is not for concurrent use.
std::unique_ptr<Renderer> MakeOsMesaRenderer(const Arena& arena, const CameraModel& camera, std::string* error);

}  // namespace imav::sim
