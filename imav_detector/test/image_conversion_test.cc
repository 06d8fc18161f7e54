// Input encodings: colour ones become the same rgb8 image, the rest are refused with a reason.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "imav_detector/image_conversion.h"

namespace imav::detector {
namespace {

cv::Mat Reference() {
  cv::Mat rgb(6, 8, CV_8UC3);
  for (int y = 0; y < rgb.rows; ++y) {
    for (int x = 0; x < rgb.cols; ++x) rgb.at<cv::Vec3b>(y, x) = cv::Vec3b(30 * x, 40 * y, 255 - 20 * x);
  }
  return rgb;
}

TEST(ImageConversion, Rgb8IsAViewWithoutCopy) {
  const cv::Mat rgb = Reference();
  ConversionBuffer buffer;
  cv::Mat out;
  std::string error;
  ASSERT_TRUE(ToRgb8(rgb, "rgb8", &buffer, &out, &error)) << error;
  EXPECT_EQ(out.data, rgb.data);
}

TEST(ImageConversion, ColourEncodingsGiveTheSameRgb) {
  const cv::Mat rgb = Reference();
  cv::Mat bgr, rgba, bgra;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  cv::cvtColor(rgb, rgba, cv::COLOR_RGB2RGBA);
  cv::cvtColor(rgb, bgra, cv::COLOR_RGB2BGRA);
  cv::Mat rgb16, bgr16, rgba16, bgra16;
  rgb.convertTo(rgb16, CV_16UC3, 257.0);
  bgr.convertTo(bgr16, CV_16UC3, 257.0);
  rgba.convertTo(rgba16, CV_16UC4, 257.0);
  bgra.convertTo(bgra16, CV_16UC4, 257.0);
  const std::vector<std::pair<std::string, cv::Mat>> inputs = {{"bgr8", bgr},     {"rgba8", rgba},   {"bgra8", bgra},
                                                               {"rgb16", rgb16}, {"bgr16", bgr16}, {"rgba16", rgba16},
                                                               {"bgra16", bgra16}};
  for (const auto& [encoding, image] : inputs) {
    ConversionBuffer buffer;
    cv::Mat out;
    std::string error;
    ASSERT_TRUE(ToRgb8(image, encoding, &buffer, &out, &error)) << encoding << ": " << error;
    ASSERT_EQ(out.type(), CV_8UC3) << encoding;
    EXPECT_EQ(cv::norm(out, rgb, cv::NORM_INF), 0.0) << encoding;
  }
}

TEST(ImageConversion, RefusesWhatCannotBeConverted) {
  ConversionBuffer buffer;
  cv::Mat out;
  const std::vector<std::tuple<std::string, cv::Mat, std::string>> cases = {
      {"mono8", cv::Mat(4, 4, CV_8UC1, cv::Scalar(9)), "grey"},
      {"mono16", cv::Mat(4, 4, CV_16UC1, cv::Scalar(9)), "grey"},
      {"bayer_rggb8", cv::Mat(4, 4, CV_8UC1, cv::Scalar(9)), "Bayer"},
      {"yuv422", cv::Mat(4, 4, CV_8UC2, cv::Scalar(9)), "unsupported"},
      {"rgb8", cv::Mat(4, 4, CV_8UC4, cv::Scalar(9)), "do not match"},
      {"rgb8", cv::Mat(), "empty"},
  };
  for (const auto& [encoding, image, expected] : cases) {
    std::string error;
    EXPECT_FALSE(ToRgb8(image, encoding, &buffer, &out, &error)) << encoding;
    EXPECT_NE(error.find(expected), std::string::npos) << encoding << ": " << error;
  }
}

TEST(ImageConversion, ImreadLayoutsHaveEncodings) {
  EXPECT_EQ(EncodingOfImread(cv::Mat(2, 2, CV_8UC3)), "bgr8");
  EXPECT_EQ(EncodingOfImread(cv::Mat(2, 2, CV_16UC4)), "bgra16");
  EXPECT_EQ(EncodingOfImread(cv::Mat(2, 2, CV_8UC1)), "mono8");
  EXPECT_EQ(EncodingOfImread(cv::Mat(2, 2, CV_32FC3)), "");
}

}  // namespace
}  // namespace imav::detector
