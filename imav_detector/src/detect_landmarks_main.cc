// detect_landmarks [--camera-info FILE.yaml] IMAGE...: one JSON line per image on stdout
// (detection_json.h). An image that cannot be used gets an ok:false line and the run goes on;
// the exit status is 0 unless the command line or the camera file is unusable (then 2).
#include <chrono>
#include <cstring>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "imav_common/camera_model.h"
#include "imav_common/config_paths.h"
#include "imav_detector/detection_json.h"
#include "imav_detector/image_conversion.h"
#include "imav_detector/landmark_detector.h"

namespace {

constexpr const char* kUsage =
    "usage: detect_landmarks [--camera-info FILE.yaml] IMAGE...\n"
    "Prints one JSON line per image: {\"image\", \"ok\", \"time_ms\", \"landmarks\": [{\"id\", \"corners\", "
    "\"score\"}]}\n"
    "(corners: outer corners TL TR BR BL in raw pixels), or {\"image\", \"ok\": false, \"error\"}.\n"
    "Default camera info: ";

}  // namespace

int main(int argc, char** argv) {
  using imav::detector::ErrorJson;
  std::string camera_path = imav::DefaultCameraInfoPath();
  std::vector<std::string> images;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--camera-info") {
      if (i + 1 >= argc) {
        std::cerr << "detect_landmarks: --camera-info needs a file\n" << kUsage << camera_path << "\n";
        return 2;
      }
      camera_path = argv[++i];
    } else if (arg == "-h" || arg == "--help") {
      std::cout << kUsage << camera_path << "\n";
      return 0;
    } else {
      images.push_back(arg);
    }
  }
  if (images.empty()) {
    std::cerr << "detect_landmarks: no image given\n" << kUsage << camera_path << "\n";
    return 2;
  }
  std::unique_ptr<imav::detector::LandmarkDetector> detector;
  try {
    detector = std::make_unique<imav::detector::LandmarkDetector>(imav::detector::DetectorOptions(),
                                                                  imav::LoadCameraInfoYaml(camera_path));
  } catch (const std::exception& e) {
    std::cerr << "detect_landmarks: " << e.what() << "\n";
    return 2;
  }

  imav::detector::ConversionBuffer buffer;
  std::vector<imav::detector::FrameDetection> detections;
  for (const std::string& path : images) {
    cv::Mat image;
    try {
      image = cv::imread(path, cv::IMREAD_UNCHANGED);
    } catch (const cv::Exception& e) {
      std::cout << ErrorJson(path, std::string("cannot decode image: ") + e.what()) << std::endl;
      continue;
    }
    if (image.empty()) {
      std::cout << ErrorJson(path, "cannot read image (missing, unreadable or not an image format OpenCV decodes)")
                << std::endl;
      continue;
    }
    const auto start = std::chrono::steady_clock::now();
    cv::Mat rgb;
    std::string error;
    const std::string encoding = imav::detector::EncodingOfImread(image);
    if (encoding.empty()) {
      error = "unsupported pixel layout (" + std::to_string(image.channels()) + " channels)";
    } else if (imav::detector::ToRgb8(image, encoding, &buffer, &rgb, &error)) {
      detector->Detect(rgb, &detections, &error);
    }
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (!error.empty()) {
      std::cout << ErrorJson(path, error) << std::endl;
    } else {
      std::cout << imav::detector::DetectionsJson(path, ms, detections) << std::endl;
    }
  }
  return 0;
}
