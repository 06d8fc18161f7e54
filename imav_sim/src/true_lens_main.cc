// true_lens: the lens and mount a simulated flight's images are made through (the simulator's
// `lens` parameter and seed), for judging a calibration. The stack never reads it.
//
//   true_lens --lens drawn|driver_published|nominal --seed N [--camera FILE] [--mount FILE]
//             [--out CAMERA.yaml]
// Prints the camera_info YAML (to --out, else stdout) and the mount's roll, pitch and yaw in
// degrees (stderr) as the simulator draws them with its default error bounds.
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>

#include "imav_common/camera_model.h"
#include "imav_common/config_paths.h"
#include "imav_sim/camera_effects.h"

namespace {

int Usage(const std::string& problem) {
  std::cerr << "true_lens: " << problem << "\n"
            << "usage: true_lens --lens drawn|driver_published|nominal --seed N [--camera FILE] [--mount FILE]"
               " [--out FILE]\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string lens_name, camera_path = imav::DefaultCameraInfoPath(), mount_path = imav::DefaultCameraMountPath(), out;
  long long seed = -1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) return Usage(a + " needs a value");
    const std::string v = argv[++i];
    if (a == "--lens") {
      lens_name = v;
    } else if (a == "--seed") {
      char* end = nullptr;
      seed = std::strtoll(v.c_str(), &end, 10);
      if (end == v.c_str() || *end != '\0' || seed < 0) return Usage("--seed takes a non-negative integer, got '" + v + "'");
    } else if (a == "--camera") {
      camera_path = v;
    } else if (a == "--mount") {
      mount_path = v;
    } else if (a == "--out") {
      out = v;
    } else {
      return Usage("unknown option " + a);
    }
  }
  imav::sim::LensParams params;
  if (!imav::sim::ParseLensKind(lens_name, &params.kind)) return Usage("--lens must be drawn, driver_published or nominal");
  if (seed < 0) return Usage("--seed is needed");
  try {
    const imav::sim::TrueLens lens = imav::sim::DrawTrueLens(imav::LoadCameraInfoYaml(camera_path),
                                                             imav::LoadCameraMount(mount_path), params,
                                                             static_cast<uint64_t>(seed));
    const std::string yaml = imav::CameraInfoYaml(lens.camera);
    if (out.empty()) {
      std::cout << yaml;
    } else {
      std::ofstream f(out);
      f << yaml;
      if (!f) return Usage("cannot write " + out);
    }
    const Eigen::Matrix3d r = lens.mount.base_to_camera_link.linear();
    std::cerr << "mount rpy_deg: [" << std::atan2(r(2, 1), r(2, 2)) * 180 / M_PI << ", "
              << std::asin(-r(2, 0)) * 180 / M_PI << ", " << std::atan2(r(1, 0), r(0, 0)) * 180 / M_PI << "]\n";
  } catch (const std::exception& e) {
    return Usage(e.what());
  }
  return 0;
}
