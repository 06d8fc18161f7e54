#include "imav_detector/colour_filter.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace imav::detector {
namespace {

// Coloured pixels of `mask` inside `q`, the number of pixels q covers and the sum of `opponent`
// over the coloured ones.
void CountInside(const cv::Mat& mask, const cv::Mat& opponent, const Quad& q, int* coloured, int* total,
                 double* level_sum) {
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const auto& p : q) {
    x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
  }
  const int u0 = std::max(0, static_cast<int>(std::floor(x0))), u1 = std::min(mask.cols - 1, static_cast<int>(std::ceil(x1)));
  const int v0 = std::max(0, static_cast<int>(std::floor(y0))), v1 = std::min(mask.rows - 1, static_cast<int>(std::ceil(y1)));
  *coloured = 0;
  *total = 0;
  *level_sum = 0.0;
  for (int v = v0; v <= v1; ++v) {
    const uint8_t* row = mask.ptr<uint8_t>(v);
    const uint8_t* op = opponent.ptr<uint8_t>(v);
    for (int u = u0; u <= u1; ++u) {
      if (!InsideQuad(q, cv::Point2d(u, v))) continue;
      ++*total;
      if (row[u]) ++*coloured, *level_sum += op[u];
    }
  }
}

}  // namespace

void FindColourCandidates(const cv::Mat& mask, const cv::Mat& opponent, const DetectorOptions& options, size_t max_candidates,
                          ColourWorkspace* ws, std::vector<ColourCandidate>* out) {
  out->clear();
  // findContours does not modify its input since OpenCV 3.2.
  cv::findContours(mask, ws->contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  const double s2 = static_cast<double>(options.coarse_scale * options.coarse_scale);
  const int margin = std::max(1, static_cast<int>(std::ceil(options.border_margin_px / options.coarse_scale)));
  // The paper's area filter first, then the (costlier) structure test on the largest blobs.
  auto& by_area = ws->by_area;
  by_area.clear();
  for (size_t i = 0; i < ws->contours.size(); ++i) {
    const double area = cv::contourArea(ws->contours[i]) * s2;
    if (area >= options.min_blob_area_px) by_area.emplace_back(area, i);
  }
  std::sort(by_area.begin(), by_area.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  for (const auto& [area, i] : by_area) {
    if (out->size() >= max_candidates) break;
    const auto& contour = ws->contours[i];
    ColourCandidate c;
    c.contour = i;
    c.box = cv::boundingRect(contour);
    if (c.box.x < margin || c.box.y < margin || c.box.x + c.box.width > mask.cols - margin ||
        c.box.y + c.box.height > mask.rows - margin) {
      continue;  // cut by the image border: partial frames are not reported
    }
    if (!QuadFromContour(contour, options.poly_epsilon_ratio, &ws->hull, &ws->poly, &c.quad)) continue;
    int coloured = 0, total = 0;
    double level_sum = 0.0;
    CountInside(mask, opponent, c.quad, &coloured, &total, &level_sum);
    if (total == 0 || coloured == 0) continue;
    c.band_fill = static_cast<double>(coloured) / total;
    c.band_level = level_sum / coloured;
    CountInside(mask, opponent, ScaleQuad(c.quad, 0.5), &coloured, &total, &level_sum);
    c.centre_fill = total > 0 ? static_cast<double>(coloured) / total : 1.0;
    if (c.band_fill > options.max_band_fill || c.centre_fill > options.max_centre_fill) continue;
    out->push_back(c);
  }
}

}  // namespace imav::detector
