// imav_calibrate BAG --out camera.yaml: the front camera's intrinsics, distortion and mount rotation
// from a recorded flight (see bundle.h and docs/calibration.md). Exit 0 on a result, 2 on input it
// cannot use (the message says which).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "imav_calibrate/bag_frames.h"
#include "imav_calibrate/bundle.h"
#include "imav_common/config_paths.h"

namespace {

constexpr const char* kUsage =
    "usage: imav_calibrate BAG... --out CAMERA.yaml [--arena FILE] [--camera-info FILE] [--camera-mount FILE]\n"
    "                      [--every N] [--image-delay S] [--namespace NS] [--no-distortion] [--no-mount]\n"
    "  BAG...         flights recorded with detector/landmarks and ekf/odom (record:=true), one camera\n"
    "  --out          where the calibrated camera_info YAML goes\n"
    "  --camera-info  the nominal lens the flight was flown with (default: imav_common's ardrone_front.yaml)\n"
    "  --every N      one image in N (default 3)\n"
    "  --image-delay  seconds by which the images' stamps are late (a driver stamping on arrival; default 0)\n";

struct Args {
  std::vector<std::string> bags;
  std::string out, arena = imav::DefaultArenaPath(), camera = imav::DefaultCameraInfoPath(),
                        mount = imav::DefaultCameraMountPath();
  imav::calibrate::BagOptions bag_options;
  imav::calibrate::CalibrationOptions options;
};

[[noreturn]] void Fail(const std::string& what) {
  std::cerr << "imav_calibrate: error: " << what << "\n";
  std::exit(2);
}

double Number(const std::string& flag, const std::string& text) {
  try {
    size_t used = 0;
    const double v = std::stod(text, &used);
    if (used == text.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  Fail(flag + " takes a number, got '" + text + "'");
}

Args Parse(int argc, char** argv) {
  Args a;
  a.bag_options.every = 3;
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) Fail(s + " needs a value");
      return argv[++i];
    };
    if (s == "-h" || s == "--help") {
      std::cout << kUsage;
      std::exit(0);
    } else if (s == "--out") {
      a.out = value();
    } else if (s == "--arena") {
      a.arena = value();
    } else if (s == "--camera-info") {
      a.camera = value();
    } else if (s == "--camera-mount") {
      a.mount = value();
    } else if (s == "--every") {
      const double n = Number(s, value());
      if (n < 1 || n != std::floor(n)) Fail("--every takes a positive integer");
      a.bag_options.every = static_cast<int>(n);
    } else if (s == "--image-delay") {
      a.bag_options.image_delay = Number(s, value());
    } else if (s == "--namespace") {
      const std::string ns = value();
      a.bag_options.topic_prefix = "/" + (ns.empty() || ns == "/" ? "" : ns.substr(ns[0] == '/') + "/");
    } else if (s == "--no-distortion") {
      a.options.estimate_distortion = false;
    } else if (s == "--no-mount") {
      a.options.estimate_mount = false;
    } else if (!s.empty() && s[0] == '-') {
      Fail("unknown option " + s + "\n" + kUsage);
    } else {
      a.bags.push_back(s);
    }
  }
  if (a.bags.empty() || a.out.empty()) Fail(std::string("a bag and --out are needed\n") + kUsage);
  return a;
}

}  // namespace

int main(int argc, char** argv) {
  const Args a = Parse(argc, argv);
  imav::calibrate::CalibrationResult r;
  imav::calibrate::BagFrames frames;
  try {
    const imav::Arena arena = imav::LoadArena(a.arena);
    const imav::CameraModel nominal = imav::LoadCameraInfoYaml(a.camera);
    const imav::CameraMount mount = imav::LoadCameraMount(a.mount);
    for (const std::string& bag : a.bags) {
      const imav::calibrate::BagFrames one = imav::calibrate::ReadBagFrames(bag, arena, a.bag_options);
      frames.frames.insert(frames.frames.end(), one.frames.begin(), one.frames.end());
      frames.images += one.images;
      frames.without_attitude += one.without_attitude;
      frames.unknown_landmarks += one.unknown_landmarks;
    }
    r = imav::calibrate::Calibrate(nominal, mount, frames.frames, a.options);
  } catch (const std::exception& e) {
    Fail(e.what());
  }
  std::ofstream f(a.out);
  f << "# Calibrated by imav_calibrate from " << a.bags.size() << " flight(s): reprojection RMS " << r.rms_before_px << " px with the\n"
    << "# nominal lens, " << r.rms_after_px << " px after, over " << r.corners_used << " corners of " << r.frames_used
    << " frames.\n"
    << imav::calibrate::CameraInfoYaml(r.camera);
  if (!f) Fail("cannot write " + a.out);
  std::printf("imav_calibrate: %d images, %d frames used (%d dropped, %d without an attitude), %d corners\n",
              frames.images, r.frames_used, r.frames_dropped, frames.without_attitude, r.corners_used);
  std::printf("%-16s %12s %12s %10s\n", "parameter", "nominal", "estimate", "sigma");
  for (const auto& p : r.parameters) std::printf("%-16s %12.4f %12.4f %10.4f\n", p.name.c_str(), p.nominal, p.value, p.sigma);
  std::printf("reprojection RMS per coordinate: %.3f px nominal, %.3f px calibrated (detector sigma RMS %.3f px, "
              "chi2/dof %.2f)\n",
              r.rms_before_px, r.rms_after_px, r.detector_sigma_rms_px, r.variance_factor);
  for (const auto& w : r.weak) std::printf("weakly observable: %s\n", w.c_str());
  std::printf("imav_calibrate: wrote %s\n", a.out.c_str());
  return 0;
}
