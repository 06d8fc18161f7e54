// render_view: the front camera's image from a body pose, written as PNG or PPM.
//
//   render_view X Y Z YAW PITCH ROLL OUT.(png|ppm) [--noise SIGMA] [--seed N] [--arena F]
//               [--camera F] [--mount F]
// X Y Z in metres and YAW PITCH ROLL in degrees give base_link in world (ENU, arena.yaml); the
// camera sits on the body as the mount file says. Defaults: the shared arena, camera and mount,
// no noise (so images are exact), seed 1.
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>

#include "imav_common/arena.h"
#include "imav_common/camera_model.h"
#include "imav_common/config_paths.h"
#include "imav_sim/renderer.h"

namespace {

int Usage(const std::string& problem) {
  std::cerr << "render_view: " << problem << "\n"
            << "usage: render_view X Y Z YAW PITCH ROLL OUT.(png|ppm) [--noise SIGMA] [--seed N]\n"
            << "                   [--arena FILE] [--camera FILE] [--mount FILE]\n"
            << "  base_link pose in world: metres and degrees (yaw, pitch, roll about z, y, x)\n";
  return 2;
}

bool ParseDouble(const char* text, double* out) {
  char* end = nullptr;
  *out = std::strtod(text, &end);
  return end != text && *end == '\0' && std::isfinite(*out);
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 8) return Usage("expected a pose (6 numbers) and an output file");
  double pose[6];
  for (int i = 0; i < 6; ++i) {
    if (!ParseDouble(argv[1 + i], &pose[i])) return Usage(std::string("not a finite number: '") + argv[1 + i] + "'");
  }
  const std::string out = argv[7];
  if (!EndsWith(out, ".png") && !EndsWith(out, ".ppm")) return Usage("the output must end in .png or .ppm");
  imav::sim::RenderSettings settings;
  settings.noise_sigma = 0.0;
  uint64_t seed = 1;
  std::string arena_file = imav::DefaultArenaPath(), camera_file = imav::DefaultCameraInfoPath(),
              mount_file = imav::DefaultCameraMountPath();
  for (int i = 8; i < argc; i += 2) {
    const std::string flag = argv[i];
    if (i + 1 >= argc) return Usage(flag + " needs a value");
    const char* value = argv[i + 1];
    double number = 0;
    if (flag == "--noise") {
      if (!ParseDouble(value, &number)) return Usage("--noise needs a number");
      settings.noise_sigma = number;
    } else if (flag == "--seed") {
      if (!ParseDouble(value, &number) || number < 0) return Usage("--seed needs a non-negative integer");
      seed = static_cast<uint64_t>(number);
    } else if (flag == "--arena") {
      arena_file = value;
    } else if (flag == "--camera") {
      camera_file = value;
    } else if (flag == "--mount") {
      mount_file = value;
    } else {
      return Usage("unknown option " + flag);
    }
  }

  try {
    const imav::Arena arena = imav::LoadArena(arena_file);
    const imav::CameraModel camera = imav::LoadCameraInfoYaml(camera_file);
    const imav::CameraMount mount = imav::LoadCameraMount(mount_file);
    constexpr double kDeg = M_PI / 180.0;
    Eigen::Isometry3d base_in_world = Eigen::Isometry3d::Identity();
    base_in_world.translation() = Eigen::Vector3d(pose[0], pose[1], pose[2]);
    base_in_world.linear() = imav::RotationFromRpy(pose[5] * kDeg, pose[4] * kDeg, pose[3] * kDeg);
    const Eigen::Isometry3d optical_in_world = base_in_world * mount.BaseToOptical();

    std::string error;
    auto renderer = imav::sim::MakeOsMesaRenderer(arena, camera, &error);
    if (!renderer) {
      std::cerr << "render_view: " << error << "\n";
      return 1;
    }
    std::vector<uint8_t> rgb;
    if (!renderer->Render(optical_in_world, optical_in_world, settings, seed, &rgb, &error)) {
      std::cerr << "render_view: " << error << "\n";
      return 1;
    }
    bool written = false;
    if (EndsWith(out, ".ppm")) {
      std::ofstream file(out, std::ios::binary);
      file << "P6\n" << camera.width << " " << camera.height << "\n255\n";
      file.write(reinterpret_cast<const char*>(rgb.data()), static_cast<std::streamsize>(rgb.size()));
      written = static_cast<bool>(file);
    } else {
      cv::Mat bgr(camera.height, camera.width, CV_8UC3);
      for (size_t i = 0; i < rgb.size(); i += 3) {
        bgr.data[i] = rgb[i + 2], bgr.data[i + 1] = rgb[i + 1], bgr.data[i + 2] = rgb[i];
      }
      written = cv::imwrite(out, bgr);
    }
    if (!written) {
      std::cerr << "render_view: cannot write '" << out << "'\n";
      return 1;
    }
  } catch (const std::exception& e) {
    std::cerr << "render_view: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
