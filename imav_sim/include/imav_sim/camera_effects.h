// The camera as it really is, on the simulator's side: the true lens and mount (which differ from
// the calibration the stack is given) and the auto-exposure. The image-space effects that act on
// pixels (rolling shutter, motion blur, vignetting) are the renderer's (render/shutter_remap.h).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "imav_common/camera_model.h"

namespace imav::sim {

// The lens and mount the camera really has. The stack is always given the nominal calibration
// (camera_info_file) and mount (camera_mount_file); the image and the ground-truth corners are
// made through the true ones.
//   nominal           the true lens is the nominal one (no calibration error)
//   drawn             the nominal one off by a careful user's calibration error, drawn per flight
//                     from the seed: fx and fy each times 1 + U(-focal_error, focal_error), cx and
//                     cy each plus U(-centre_error, centre_error) pixels, k1 plus U(-k1_error,
//                     k1_error), and the camera link turned by U(-mount_error, mount_error) in each
//                     of roll, pitch and yaw
//   driver_published  ardrone_autonomy's published calibration (DriverCalibration), the nominal
//                     mount: a stress case, its cy 58 px from ours (about 6 degrees of pitch)
struct LensParams {
  enum class Kind { kNominal, kDrawn, kDriver };
  Kind kind = Kind::kNominal;
  double focal_error = 0.01;          // fraction
  double centre_error = 5.0;          // pixels
  double k1_error = 0.02;
  double mount_error = 0.5 * M_PI / 180.0;  // rad
};

// "nominal", "drawn", "driver_published"; false for another name.
bool ParseLensKind(const std::string& name, LensParams::Kind* kind);
const char* LensKindName(LensParams::Kind kind);

struct TrueLens {
  CameraModel camera;
  CameraMount mount;
};

// The true lens and mount for `params` and the flight's `seed` (one stream of its own, so the other
// streams are unchanged). kNominal returns the nominal ones unchanged.
TrueLens DrawTrueLens(const CameraModel& nominal, const CameraMount& nominal_mount, const LensParams& params,
                      uint64_t seed);

// ardrone_autonomy's data/camera_info/ardrone_front.yaml for 640x360: fx 569.88, fy 568.01,
// cx 331.40, cy 135.88, k1 -0.5266, k2 0.2744, p1 0.0211, p2 -0.0064, k3 0; the size and name
// of `nominal`.
CameraModel DriverCalibration(const CameraModel& nominal);

// Auto-exposure: a gain on the light that follows the scene's brightness. After each frame the
// gain moves towards target / brightness (the frame's mean luma (R + 2G + B) / 4, on a grid of
// every 4th pixel of every 4th row, as exposed: with the gain, the vignetting and the noise) in
// the logarithm, by the share 1 - exp(-frame_period / time_constant): a first-order lag of the
// log gain, clamped to [min_gain, max_gain]. A new simulation starts at gain 1. Deterministic.
struct AutoExposureParams {
  bool enabled = false;
  double target = 125.0;        // grey levels: the take-off view's mean luma at gain 1, without vignetting
  double time_constant = 0.3;   // s
  double min_gain = 0.5, max_gain = 2.0;
};

class AutoExposure {
 public:
  AutoExposure(const AutoExposureParams& params, double frame_rate);
  double Gain() const { return gain_; }
  // Meters a frame made with Gain() (rgb8, rows top-down) and updates the gain for the next.
  void Observe(const std::vector<uint8_t>& rgb, int width, int height);
  static double MeanLuma(const std::vector<uint8_t>& rgb, int width, int height);

 private:
  AutoExposureParams params_;
  double share_;
  double gain_ = 1.0;
};

// Empty when usable, else what is wrong (names the parameter).
std::string ValidateCameraEffects(const LensParams& lens, const AutoExposureParams& auto_exposure);

}  // namespace imav::sim
