// Test scenes: the simulator's OSMesa renderer seen from chosen body poses, with ground truth from
// projecting the arena's outer corners through the camera model.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "imav_common/arena.h"
#include "imav_common/camera_model.h"
#include "imav_sim/renderer.h"

#include "imav_detector/detector_options.h"

namespace imav::detector::test {

// The detector's options for imav_sim's pictures: its pixels are 255 x linear radiance, no tone curve.
inline DetectorOptions SimulatorOptions() {
  DetectorOptions o;
  o.gamma = 1.0;
  return o;
}

// The drone in front of the façade: `distance` metres from it (along -x), `lateral` along y,
// camera body at `height`; yaw and pitch of the body in degrees (REP-103: positive pitch = nose down).
struct ViewPose {
  double distance, lateral, height, yaw_deg, pitch_deg;
};

struct TruthFrame {
  std::string id;
  std::array<Eigen::Vector2d, 4> corners;  // raw pixels, TL TR BR BL
  bool fully_in_view = false;              // every point of the outer outline inside the image,
                                           // `margin` pixels clear of its border
  bool partly_in_view = false;             // some but not all of it inside the image
  double height_px = 0.0;                  // the shorter of the two vertical sides
};

class SceneRenderer {
 public:
  // Uses the shared arena, camera and mount files (config_paths.h) unless given an arena.
  SceneRenderer();
  explicit SceneRenderer(const Arena& arena);

  const Arena& arena() const { return arena_; }
  const CameraModel& camera() const { return camera_; }
  Eigen::Isometry3d OpticalInWorld(const ViewPose& pose) const;
  std::vector<TruthFrame> Truth(const ViewPose& pose, double margin) const;
  // rgb8, rows top-down; throws std::runtime_error when rendering fails.
  std::vector<uint8_t> Render(const ViewPose& pose, const sim::RenderSettings& settings, uint64_t seed);
  // The same with motion blur: the camera moves from `start` to `end` over the exposure
  // (settings.motion_blur_samples sub-frames).
  std::vector<uint8_t> RenderMoving(const ViewPose& start, const ViewPose& end, const sim::RenderSettings& settings,
                                    uint64_t seed);

 private:
  Arena arena_;
  CameraModel camera_;
  CameraMount mount_;
  std::unique_ptr<sim::Renderer> renderer_;
};

}  // namespace imav::detector::test
