// Input images to the detector's rgb8, by ROS encoding name (sensor_msgs/image_encodings).
// Colour encodings of 8 or 16 bits with 3 or 4 channels are converted; grey, Bayer and other
// encodings are refused with the reason (the frames are told apart by colour only).
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace imav::detector {

// Reused conversion buffers (no allocation per frame once sized).
struct ConversionBuffer {
  cv::Mat narrowed;   // 16 bits to 8
  cv::Mat converted;  // channel order and alpha removed
};

// `image` holds pixels in `encoding`. On success `*rgb` is `image` itself when it already is rgb8
// (no copy), else a conversion written into `*buffer` (reused from call to call).
bool ToRgb8(const cv::Mat& image, const std::string& encoding, ConversionBuffer* buffer, cv::Mat* rgb, std::string* error);

// The encoding of an image as cv::imread loads it (BGR order): "bgr8", "bgra16", "mono8", ...;
// an empty string for layouts with no encoding name.
std::string EncodingOfImread(const cv::Mat& image);

}  // namespace imav::detector
