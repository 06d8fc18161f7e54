// The paper's colour filter on the coarse maps: connected blobs of the colour grown from seeds (a
// hysteresis on chroma), their outlines and quadrilaterals, and the frame-structure test (a
// coloured band around an opening not of its colour). Blobs are kept as runs of pixels per row,
// which is all the later stages ask of them (membership, area, hull, coverage of a quadrilateral).
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "imav_detector/detector_options.h"
#include "imav_detector/opponent_colour.h"
#include "imav_detector/quad.h"

namespace imav::detector {

// Horizontal runs of mask pixels, 8-connected into labelled blobs.
class BlobRuns {
 public:
  struct Run {
    int y, x0, x1;  // x1 inclusive
    int label;
  };
  // Runs of the non-zero pixels of `mask` (CV_8UC1) and their 8-connected blobs, labels 0..count-1.
  void Build(const cv::Mat& mask);
  int count() const { return count_; }
  int LabelAt(int x, int y) const;  // -1 outside every blob
  const std::vector<Run>& runs() const { return runs_; }
  int rows() const { return rows_; }
  int cols() const { return cols_; }
  // Pixels of blob `label` inside the convex, clockwise quadrilateral `q`, and the pixels q covers.
  void CountInside(int label, const Quad& q, int* coloured, int* total) const;

 private:
  int Find(int i);
  std::vector<Run> runs_;
  std::vector<int> row_start_;  // rows + 1 entries: runs of row y are [row_start_[y], row_start_[y + 1])
  std::vector<int> parent_;
  int count_ = 0, rows_ = 0, cols_ = 0;
};

struct ColourCandidate {
  Colour colour = kRed;
  int label = 0;                   // in ColourWorkspace::blobs (until the next call)
  cv::Rect box;                    // the blob's bounding box, coarse pixels
  std::vector<cv::Point> outline;  // its runs' end pixels (their convex hull is the blob's)
  bool has_quad = false;
  Quad quad;                       // the outline's quadrilateral, coarse pixels, TL TR BR BL
  double area = 0;                 // coloured coarse pixels
  double band_fill = 1, centre_fill = 1;
  bool touches_border = false;     // within the border margin: a frame cut by the image's edge
  bool frame_like = false;         // a quadrilateral with a band round an opening
};

// Reused buffers (no allocation per frame once grown).
struct ColourWorkspace {
  cv::Mat closed, kernel;
  BlobRuns blobs;
  std::vector<int> area, seeded, x0, y0, x1, y1;
  std::vector<std::pair<int, int>> by_area;  // (area, label)
  std::vector<cv::Point> hull, poly;
};

// Blobs of one colour with at least `min_area_coarse` pixels, largest first, at most
// `max_candidates`. `margin` is the border margin in coarse pixels.
void FindColourCandidates(const CoarseMaps& maps, Colour colour, const DetectorOptions& options, int margin,
                          double min_area_coarse, size_t max_candidates, ColourWorkspace* ws,
                          std::vector<ColourCandidate>* out);

}  // namespace imav::detector
