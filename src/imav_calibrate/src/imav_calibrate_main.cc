// imav_calibrate BAG --out camera.yaml: the front camera's intrinsics, distortion and mount rotation
// from a recorded flight (see bundle.h and docs/calibration.md). Exit 0 on a result, 2 on input it
// cannot use (the message says which).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "imav_calibrate/bag_frames.h"
#include "imav_calibrate/bundle.h"
#include "imav_common/config_paths.h"

namespace {

constexpr const char* kUsage =
    "usage: imav_calibrate BAG... --out CAMERA.yaml [--arena FILE] [--camera-info FILE] [--camera-mount FILE]\n"
    "                      [--every N] [--image-delay S] [--namespace NS] [--no-distortion] [--no-mount]\n"
    "  BAG...         flights recorded with detector/landmarks and ardrone/navdata (record:=true), one camera\n"
    "  --out          where the calibrated camera_info YAML goes\n"
    "  --camera-info  the nominal lens the flight was flown with (default: imav_common's ardrone_front.yaml)\n"
    "  --every N      one image in N (default 3)\n"
    "  --image-delay  seconds by which the images' stamps are later than the attitude's (default 0)\n"
    "  --attitude-from-ekf  roll and pitch priors from ekf/odom instead of navdata's rotX, rotY\n"
    "  --global-shutter     no rolling-shutter readout (estimated by default from the frames' motion)\n"
    "  --readout S          a rolling shutter's known readout, first row to last, s (held, not estimated)\n"
    "  --evaluate TRUE.yaml  simulated flights: judge against the ground truth in the bags and the true lens\n"
    "                 (the detector's corner error, PnP's camera position RMS through each lens)\n"
    "  --json FILE    the result, machine-readable\n";

struct Args {
  std::vector<std::string> bags;
  std::string out, evaluate, json, arena = imav::DefaultArenaPath(), camera = imav::DefaultCameraInfoPath(),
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
    } else if (s == "--evaluate") {
      a.evaluate = value();
    } else if (s == "--json") {
      a.json = value();
    } else if (s == "--global-shutter") {
      a.options.estimate_readout = false;
      a.options.readout = 0.0;
    } else if (s == "--readout") {
      a.options.readout = Number(s, value());
      if (a.options.readout < 0.0 || a.options.readout > 0.1) Fail("--readout takes seconds in [0, 0.1]");
      a.options.estimate_readout = false;
    } else if (s == "--attitude-from-ekf") {
      a.bag_options.attitude_from_ekf = true;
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
  Args a = Parse(argc, argv);
  imav::calibrate::CalibrationResult r;
  imav::calibrate::BagFrames frames;
  imav::CameraModel nominal, truth;
  try {
    const imav::Arena arena = imav::LoadArena(a.arena);
    nominal = imav::LoadCameraInfoYaml(a.camera);
    const imav::CameraMount mount = imav::LoadCameraMount(a.mount);
    if (!a.evaluate.empty()) {
      truth = imav::LoadCameraInfoYaml(a.evaluate);
      a.bag_options.read_truth = true;
      a.bag_options.camera_in_base = mount.BaseToOptical().translation();
    }
    for (const std::string& bag : a.bags) {
      const imav::calibrate::BagFrames one = imav::calibrate::ReadBagFrames(bag, arena, a.bag_options);
      frames.frames.insert(frames.frames.end(), one.frames.begin(), one.frames.end());
      frames.camera_truth.insert(frames.camera_truth.end(), one.camera_truth.begin(), one.camera_truth.end());
      frames.corner_errors.insert(frames.corner_errors.end(), one.corner_errors.begin(), one.corner_errors.end());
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
    << imav::CameraInfoYaml(r.camera);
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
  if (!r.well_determined) {
    std::printf("imav_calibrate: WARNING: fx, fy, cx or cy is known to worse than %.1f px: the flight's views are too "
                "few or too alike; fly the calibration manoeuvre (docs/calibration.md)\n", a.options.max_sigma_px);
  }

  std::ostringstream js;
  js.precision(10);
  js << "{\"well_determined\": " << (r.well_determined ? "true" : "false") << ", \"frames_used\": " << r.frames_used << ", \"corners_used\": " << r.corners_used
     << ", \"rms_before_px\": " << r.rms_before_px << ", \"rms_after_px\": " << r.rms_after_px
     << ", \"detector_sigma_rms_px\": " << r.detector_sigma_rms_px << ", \"variance_factor\": " << r.variance_factor
     << ", \"parameters\": {";
  for (size_t i = 0; i < r.parameters.size(); ++i) {
    const auto& p = r.parameters[i];
    js << (i ? ", " : "") << "\"" << p.name << "\": {\"nominal\": " << p.nominal << ", \"value\": " << p.value
       << ", \"sigma\": " << p.sigma << "}";
  }
  js << "}";
  if (!a.evaluate.empty()) {
    double sum = 0.0;
    for (const auto& e : frames.corner_errors) sum += e.squaredNorm();
    const double corner_rms = frames.corner_errors.empty() ? 0.0 : std::sqrt(sum / (2.0 * frames.corner_errors.size()));
    int n_nominal = 0, n_calibrated = 0, n_truth = 0;
    const double pnp_nominal = imav::calibrate::PnpPositionRms(nominal, frames.frames, frames.camera_truth, &n_nominal);
    const double pnp_calibrated = imav::calibrate::PnpPositionRms(r.camera, frames.frames, frames.camera_truth, &n_calibrated);
    const double pnp_truth = imav::calibrate::PnpPositionRms(truth, frames.frames, frames.camera_truth, &n_truth);
    std::printf("evaluation: detector corner error %.3f px RMS per coordinate over %zu corners (reprojection after "
                "calibration %.2fx it)\n", corner_rms, frames.corner_errors.size(), r.rms_after_px / corner_rms);
    std::printf("evaluation: PnP camera position RMS %.4f m nominal lens, %.4f m calibrated, %.4f m true lens "
                "(%d frames; calibrated / true %.3f)\n", pnp_nominal, pnp_calibrated, pnp_truth, n_truth,
                pnp_calibrated / pnp_truth);
    const double t[4] = {truth.K(0, 0), truth.K(1, 1), truth.K(0, 2), truth.K(1, 2)};
    js << ", \"evaluation\": {\"corner_error_rms_px\": " << corner_rms << ", \"corners\": " << frames.corner_errors.size()
       << ", \"pnp_rms_m\": {\"nominal\": " << pnp_nominal << ", \"calibrated\": " << pnp_calibrated
       << ", \"true\": " << pnp_truth << "}, \"pnp_frames\": " << n_truth << ", \"true\": {\"fx\": " << t[0]
       << ", \"fy\": " << t[1] << ", \"cx\": " << t[2] << ", \"cy\": " << t[3] << "}}";
  }
  js << "}\n";
  if (!a.json.empty()) {
    std::ofstream jf(a.json);
    jf << js.str();
    if (!jf) Fail("cannot write " + a.json);
  }
  return 0;
}
