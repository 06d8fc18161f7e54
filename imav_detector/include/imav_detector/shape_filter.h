// The paper's shape filter around one colour candidate: Canny edges, dilation, and the contours
// that fit a rectangle. It runs on the candidate's opponent channel (coarse), where the façade's own
// edges (floor line, roof, openings) are flat, so they cannot merge with the frame's outline.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "imav_detector/detector_options.h"
#include "imav_detector/quad.h"

namespace imav::detector {

struct ShapeWorkspace {
  cv::Mat edges, dilated;  // full coarse size; the filter works in ROIs of them
  cv::Mat kernel;
  std::vector<std::vector<cv::Point>> contours;
  std::vector<cv::Point> hull, poly;
};

// The best overlap (IoU) between `colour_quad` and a rectangle-like edge contour found in `roi`
// of `opponent` (coarse pixels), or 0 when no edge contour fits a rectangle.
double ShapeAgreement(const cv::Mat& opponent, const cv::Rect& roi, const Quad& colour_quad,
                      const DetectorOptions& options, ShapeWorkspace* ws);

}  // namespace imav::detector
