#include "imav_detector/image_conversion.h"

#include <map>
#include <opencv2/imgproc.hpp>

namespace imav::detector {
namespace {

struct Layout {
  int type;
  int to_rgb;  // cv::ColorConversionCodes, or -1 when already RGB with 3 channels
};

const std::map<std::string, Layout>& ColourLayouts() {
  static const std::map<std::string, Layout> layouts = {
      {"rgb8", {CV_8UC3, -1}},
      {"bgr8", {CV_8UC3, cv::COLOR_BGR2RGB}},
      {"rgba8", {CV_8UC4, cv::COLOR_RGBA2RGB}},
      {"bgra8", {CV_8UC4, cv::COLOR_BGRA2RGB}},
      {"rgb16", {CV_16UC3, -1}},
      {"bgr16", {CV_16UC3, cv::COLOR_BGR2RGB}},
      {"rgba16", {CV_16UC4, cv::COLOR_RGBA2RGB}},
      {"bgra16", {CV_16UC4, cv::COLOR_BGRA2RGB}},
  };
  return layouts;
}

}  // namespace

bool ToRgb8(const cv::Mat& image, const std::string& encoding, ConversionBuffer* buffer, cv::Mat* rgb, std::string* error) {
  if (image.empty()) {
    *error = "empty image (no pixels)";
    return false;
  }
  const auto it = ColourLayouts().find(encoding);
  if (it == ColourLayouts().end()) {
    if (encoding.rfind("mono", 0) == 0 || encoding == "8UC1" || encoding == "16UC1") {
      *error = "grey image (" + encoding + "): the door and window frames are found by colour, an RGB image is needed";
    } else if (encoding.rfind("bayer", 0) == 0) {
      *error = "Bayer image (" + encoding + ") is not supported: debayer it first (image_proc)";
    } else {
      *error = "unsupported encoding '" + encoding + "' (rgb8, bgr8, rgba8, bgra8 and their 16-bit forms are)";
    }
    return false;
  }
  const Layout& layout = it->second;
  if (image.type() != layout.type) {
    *error = "pixel data do not match encoding '" + encoding + "' (OpenCV type " + std::to_string(image.type()) + ")";
    return false;
  }
  if (layout.type == CV_8UC3 && layout.to_rgb < 0) {
    *rgb = image;
    return true;
  }
  if (image.depth() == CV_16U) {
    // 16 bits to 8: 65535 -> 255, rounded.
    cv::Mat& narrowed = buffer->narrowed;
    image.convertTo(narrowed, CV_MAKETYPE(CV_8U, image.channels()), 1.0 / 257.0);
    if (layout.to_rgb < 0) {
      *rgb = narrowed;
      return true;
    }
    cv::cvtColor(narrowed, buffer->converted, layout.to_rgb);
    *rgb = buffer->converted;
    return true;
  }
  cv::cvtColor(image, buffer->converted, layout.to_rgb);
  *rgb = buffer->converted;
  return true;
}

std::string EncodingOfImread(const cv::Mat& image) {
  switch (image.type()) {
    case CV_8UC1: return "mono8";
    case CV_16UC1: return "mono16";
    case CV_8UC3: return "bgr8";
    case CV_8UC4: return "bgra8";
    case CV_16UC3: return "bgr16";
    case CV_16UC4: return "bgra16";
    default: return "";
  }
}

}  // namespace imav::detector
