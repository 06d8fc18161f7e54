#include "imav_detector/shape_filter.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace imav::detector {

double ShapeAgreement(const cv::Mat& opponent, const cv::Rect& roi, const Quad& colour_quad,
                      const DetectorOptions& options, ShapeWorkspace* ws) {
  ws->edges.create(opponent.size(), CV_8UC1);
  ws->dilated.create(opponent.size(), CV_8UC1);
  const int k = 2 * options.dilate_px + 1;
  if (ws->kernel.rows != k) ws->kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(k, k));
  const cv::Rect r = roi & cv::Rect(0, 0, opponent.cols, opponent.rows);
  if (r.width < 8 || r.height < 8) return 0.0;
  cv::Mat edges = ws->edges(r), dilated = ws->dilated(r);
  cv::Canny(opponent(r), edges, options.canny_low, options.canny_high);
  // Isolated: the buffers' pixels outside the ROI are stale from earlier candidates.
  cv::dilate(edges, dilated, ws->kernel, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT | cv::BORDER_ISOLATED);
  cv::findContours(dilated, ws->contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE, r.tl());
  const double colour_area = std::abs(QuadArea(colour_quad));
  double best = 0.0;
  for (const auto& contour : ws->contours) {
    Quad q;
    if (!QuadFromContour(contour, options.poly_epsilon_ratio, &ws->hull, &ws->poly, &q)) continue;
    if (std::abs(QuadArea(q)) < 0.5 * colour_area) continue;
    if (!IsPlausibleRectangle(q, options)) continue;
    best = std::max(best, QuadIou(q, colour_quad));
  }
  return best;
}

}  // namespace imav::detector
