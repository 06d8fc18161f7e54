// Bad input through the library: the detector refuses it with a reason and returns nothing.
#include <gtest/gtest.h>

#include "imav_common/config_paths.h"
#include "imav_detector/detection_json.h"
#include "imav_detector/landmark_detector.h"

#include <nlohmann/json.hpp>

namespace imav::detector {
namespace {

CameraModel Camera() { return LoadCameraInfoYaml(DefaultCameraInfoPath()); }

TEST(DetectorInput, RefusesEmptyTinyMisTypedAndMisSizedImages) {
  LandmarkDetector detector(DetectorOptions(), Camera());
  const std::vector<std::pair<cv::Mat, std::string>> cases = {
      {cv::Mat(), "empty"},
      {cv::Mat(1, 1, CV_8UC3, cv::Scalar(0, 0, 255)), "1x1"},
      {cv::Mat(360, 640, CV_8UC1, cv::Scalar(0)), "RGB"},
      {cv::Mat(360, 640, CV_16UC3, cv::Scalar(0)), "RGB"},
      {cv::Mat(480, 640, CV_8UC3, cv::Scalar(0)), "640x480"},
  };
  for (const auto& [image, expected] : cases) {
    std::vector<FrameDetection> out(1);
    std::string error;
    EXPECT_FALSE(detector.Detect(image, &out, &error)) << expected;
    EXPECT_TRUE(out.empty());
    EXPECT_NE(error.find(expected), std::string::npos) << error;
  }
}

TEST(DetectorInput, UniformImagesGiveNoDetections) {
  LandmarkDetector detector(DetectorOptions(), Camera());
  for (const cv::Scalar& colour : {cv::Scalar(0, 0, 0), cv::Scalar(255, 255, 255), cv::Scalar(204, 20, 20),
                                   cv::Scalar(20, 50, 204)}) {
    std::vector<FrameDetection> out;
    std::string error;
    EXPECT_TRUE(detector.Detect(cv::Mat(360, 640, CV_8UC3, colour), &out, &error)) << error;
    EXPECT_TRUE(out.empty());
  }
}

TEST(DetectorInput, RefusesBadOptionsAndCameras) {
  DetectorOptions bad;
  bad.coarse_scale = 9;
  EXPECT_THROW(LandmarkDetector(bad, Camera()), std::invalid_argument);
  CameraModel tiny = Camera();
  tiny.width = tiny.height = 1;
  EXPECT_THROW(LandmarkDetector(DetectorOptions(), tiny), std::invalid_argument);
}

TEST(DetectionJson, LinesHoldTheIssuesFields) {
  FrameDetection d;
  d.id = kWindowId;
  d.score = 0.75;
  for (int k = 0; k < 4; ++k) d.corners_raw[k] = Eigen::Vector2d(10.0 + k, 20.5 - k);
  const auto ok = nlohmann::json::parse(DetectionsJson("a b.png", 1.25, {d}));
  EXPECT_EQ(ok["image"], "a b.png");
  EXPECT_EQ(ok["ok"], true);
  EXPECT_DOUBLE_EQ(ok["time_ms"].get<double>(), 1.25);
  ASSERT_EQ(ok["landmarks"].size(), 1u);
  EXPECT_EQ(ok["landmarks"][0]["id"], "window");
  EXPECT_DOUBLE_EQ(ok["landmarks"][0]["score"].get<double>(), 0.75);
  ASSERT_EQ(ok["landmarks"][0]["corners"].size(), 4u);
  EXPECT_DOUBLE_EQ(ok["landmarks"][0]["corners"][3][0].get<double>(), 13.0);
  EXPECT_DOUBLE_EQ(ok["landmarks"][0]["corners"][3][1].get<double>(), 17.5);
  const auto bad = nlohmann::json::parse(ErrorJson("x.png", "cannot read"));
  EXPECT_EQ(bad["ok"], false);
  EXPECT_EQ(bad["error"], "cannot read");
  EXPECT_FALSE(bad.contains("landmarks"));
  EXPECT_EQ(DetectionsJson("n.png", 0.5, {}).find('\n'), std::string::npos);
}

}  // namespace
}  // namespace imav::detector
