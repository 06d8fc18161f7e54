// The paper's colour filter on one coarse mask: contours of the thresholded opponent channel, small
// areas removed; then the frame-structure test (a coloured band around an opening not of its colour).
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "imav_detector/detector_options.h"
#include "imav_detector/quad.h"

namespace imav::detector {

struct ColourCandidate {
  Quad quad;           // outer quadrilateral of the blob, coarse pixels, TL TR BR BL
  cv::Rect box;        // the blob's bounding box, coarse pixels
  size_t contour;      // its outline: index into ColourWorkspace::contours (until the next call)
  double band_fill;    // coloured pixels / quadrilateral area
  double centre_fill;  // coloured fraction of the quadrilateral's central half
  double band_level;   // mean opponent value of the band (grey levels): the frame's contrast
};

// Reused buffers (no allocation per frame once they have grown).
struct ColourWorkspace {
  std::vector<std::vector<cv::Point>> contours;
  std::vector<cv::Point> hull, poly;
  std::vector<std::pair<double, size_t>> by_area;  // (area, contour index)
};

// Candidates of one colour, largest first, at most `max_candidates`. A blob touching the image
// border (within the options' margin) is a partial frame and is not a candidate; neither is a blob
// that fails the structure test. `mask` (and `opponent`, the channel it thresholds) are left unchanged.
void FindColourCandidates(const cv::Mat& mask, const cv::Mat& opponent, const DetectorOptions& options, size_t max_candidates,
                          ColourWorkspace* ws, std::vector<ColourCandidate>* out);

}  // namespace imav::detector
