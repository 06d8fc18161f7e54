// The paper's colour space (eq. 1-2): O1 = (R - G)/sqrt(2) enhances red, O2 = (B - G)/sqrt(2) blue.
#pragma once

#include <opencv2/core.hpp>

#include "imav_detector/detector_options.h"

namespace imav::detector {

enum Colour { kRed = 0, kBlue = 1 };

// The coarse search's images, binned by DetectorOptions::coarse_scale: the opponent channel of
// each colour (saturated to 0-255, negatives to 0) and its thresholded mask (255 = the colour).
// Allocated once per image size and reused.
struct CoarseMaps {
  cv::Mat binned;       // CV_8UC3, the image binned (unused at coarse_scale 1)
  cv::Mat opponent[2];  // CV_8UC1
  cv::Mat mask[2];      // CV_8UC1
};

// One pass over an rgb8 image (CV_8UC3): bins, converts and thresholds (options' colour filter).
void ComputeCoarseMaps(const cv::Mat& rgb, const DetectorOptions& options, CoarseMaps* maps);

// The signed opponent value of `colour` at a full-resolution pixel position (bilinear; positions
// outside the image are clamped to its border).
double OpponentAt(const cv::Mat& rgb, Colour colour, double u, double v);

}  // namespace imav::detector
