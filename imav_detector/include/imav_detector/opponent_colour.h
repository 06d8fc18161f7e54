// The colour filter's maps (the paper's opponent colours, eq. 1-2: red against green, blue against
// green, here normalised by the pixel's brightest channel and limited to a hue window), on the image
// binned by the coarse scale, and the linear intensity the refinement measures edges on.
#pragma once

#include <array>
#include <opencv2/core.hpp>

#include "imav_detector/detector_options.h"

namespace imav::detector {

enum Colour { kRed = 0, kBlue = 1 };

// Allocated once per image size and reused.
struct CoarseMaps {
  int scale = 1;
  cv::Mat binned;      // CV_8UC3, the image binned
  cv::Mat chroma[2];   // CV_8UC1: 255 (max - min) / max for pixels of the colour's hue, else 0
  cv::Mat small[2], background[2];  // CV_8UC1: the chroma binned by 4 more, and its local mean
  cv::Mat grow[2];     // CV_8UC1: the pixels a blob may grow into
};

// One pass over an rgb8 image (CV_8UC3): bins, classifies and thresholds.
void ComputeCoarseMaps(const cv::Mat& rgb, const DetectorOptions& options, int scale, CoarseMaps* maps);

// 8-bit value to linear intensity: (v / 255)^gamma.
struct LinearLut {
  std::array<float, 256> v{};
  explicit LinearLut(double gamma = 2.2);
};

}  // namespace imav::detector
