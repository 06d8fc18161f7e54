#include "imav_sim/camera_effects.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "imav_sim/random.h"

namespace imav::sim {
namespace {

constexpr uint64_t kLensStream = 30;  // MixSeed stream of the drawn lens

}  // namespace

bool ParseLensKind(const std::string& name, LensParams::Kind* kind) {
  if (name == "nominal") return *kind = LensParams::Kind::kNominal, true;
  if (name == "drawn") return *kind = LensParams::Kind::kDrawn, true;
  if (name == "driver_published") return *kind = LensParams::Kind::kDriver, true;
  return false;
}

const char* LensKindName(LensParams::Kind kind) {
  switch (kind) {
    case LensParams::Kind::kNominal: return "nominal";
    case LensParams::Kind::kDrawn: return "drawn";
    case LensParams::Kind::kDriver: return "driver_published";
  }
  return "?";
}

CameraModel DriverCalibration(const CameraModel& nominal) {
  CameraModel c = nominal;
  c.K << 569.883158064802, 0.0, 331.403348466206, 0.0, 568.007065238522, 135.879365106014, 0.0, 0.0, 1.0;
  c.D = {-0.526629354780687, 0.274357114262035, 0.0211426202132638, -0.0063942451330052, 0.0};
  return c;
}

TrueLens DrawTrueLens(const CameraModel& nominal, const CameraMount& nominal_mount, const LensParams& p, uint64_t seed) {
  TrueLens t{nominal, nominal_mount};
  if (p.kind == LensParams::Kind::kDriver) t.camera = DriverCalibration(nominal);
  if (p.kind != LensParams::Kind::kDrawn) return t;
  // U(-1, 1) from splitmix64 draws of the lens's stream, in a fixed order.
  uint64_t draw = 0;
  const uint64_t stream = MixSeed(seed, kLensStream);
  auto symmetric = [&] { return 2.0 * ((static_cast<double>(MixSeed(stream, draw++) >> 11) + 0.5) * 0x1p-53) - 1.0; };
  t.camera.K(0, 0) *= 1.0 + p.focal_error * symmetric();
  t.camera.K(1, 1) *= 1.0 + p.focal_error * symmetric();
  t.camera.K(0, 2) += p.centre_error * symmetric();
  t.camera.K(1, 2) += p.centre_error * symmetric();
  t.camera.D[0] += p.k1_error * symmetric();
  const double roll = p.mount_error * symmetric(), pitch = p.mount_error * symmetric(), yaw = p.mount_error * symmetric();
  t.mount.base_to_camera_link.linear() = nominal_mount.base_to_camera_link.linear() * RotationFromRpy(roll, pitch, yaw);
  return t;
}

AutoExposure::AutoExposure(const AutoExposureParams& params, double frame_rate)
    : params_(params), share_(1.0 - std::exp(-1.0 / (frame_rate * params.time_constant))) {}

double AutoExposure::MeanLuma(const std::vector<uint8_t>& rgb, int width, int height) {
  uint64_t sum = 0, n = 0;
  for (int v = 2; v < height; v += 4) {
    const uint8_t* row = rgb.data() + static_cast<size_t>(v) * width * 3;
    for (int u = 2; u < width; u += 4) {
      const uint8_t* p = row + 3 * u;
      sum += p[0] + 2u * p[1] + p[2];
      ++n;
    }
  }
  return n ? static_cast<double>(sum) / (4.0 * static_cast<double>(n)) : 0.0;
}

void AutoExposure::Observe(const std::vector<uint8_t>& rgb, int width, int height) {
  if (!params_.enabled || rgb.size() < static_cast<size_t>(width) * height * 3) return;
  const double luma = std::max(MeanLuma(rgb, width, height), 0.5);
  const double log_gain = std::log(gain_) + share_ * (std::log(params_.target) - std::log(luma));
  gain_ = std::clamp(std::exp(log_gain), params_.min_gain, params_.max_gain);
}

std::string ValidateCameraEffects(const LensParams& lens, const AutoExposureParams& a) {
  std::ostringstream e;
  auto bounded = [&](double v, double hi, const char* name) {
    if (!(v >= 0 && v <= hi)) e << name << " must be in [0, " << hi << "] (is " << v << "); ";
  };
  bounded(lens.focal_error, 0.2, "lens_focal_error");
  bounded(lens.centre_error, 50.0, "lens_centre_error");
  bounded(lens.k1_error, 0.2, "lens_k1_error");
  bounded(lens.mount_error, 10.0 * M_PI / 180.0, "lens_mount_error_deg (radians)");
  if (a.enabled) {
    if (!(a.target > 0 && a.target < 255)) e << "auto_exposure_target must be in (0, 255); ";
    if (!(a.time_constant > 0 && std::isfinite(a.time_constant))) e << "auto_exposure_time_constant must be > 0; ";
    // The renderer's gains stay below 4 (ShutterRemap::kMaxGain).
    if (!(a.min_gain > 0 && a.min_gain <= 1 && a.max_gain >= 1 && a.max_gain < 4)) {
      e << "auto_exposure gains must satisfy 0 < min_gain <= 1 <= max_gain < 4; ";
    }
  }
  return e.str();
}

}  // namespace imav::sim
