#include "imav_detector/colour_filter.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace imav::detector {
namespace {

// The x-interval [*xl, *xr] (pixel centres) of row y inside the convex quadrilateral q; false when empty.
bool RowSpan(const Quad& q, int y, int cols, int* xl, int* xr) {
  double lo = 1e300, hi = -1e300;
  for (int i = 0; i < 4; ++i) {
    const cv::Point2d& a = q[i];
    const cv::Point2d& b = q[(i + 1) % 4];
    if ((a.y <= y && b.y >= y) || (b.y <= y && a.y >= y)) {
      if (a.y == b.y) {
        lo = std::min(lo, std::min(a.x, b.x)), hi = std::max(hi, std::max(a.x, b.x));
      } else {
        const double x = a.x + (y - a.y) / (b.y - a.y) * (b.x - a.x);
        lo = std::min(lo, x), hi = std::max(hi, x);
      }
    }
  }
  if (lo > hi) return false;
  *xl = std::max(0, static_cast<int>(std::ceil(lo))), *xr = std::min(cols - 1, static_cast<int>(std::floor(hi)));
  return *xl <= *xr;
}

}  // namespace

int BlobRuns::Find(int i) {
  while (parent_[i] != i) i = parent_[i] = parent_[parent_[i]];
  return i;
}

void BlobRuns::Build(const cv::Mat& mask) {
  rows_ = mask.rows, cols_ = mask.cols;
  runs_.clear();
  row_start_.assign(static_cast<size_t>(rows_) + 1, 0);
  parent_.clear();
  int prev_begin = 0, prev_end = 0;
  for (int y = 0; y < rows_; ++y) {
    row_start_[y] = static_cast<int>(runs_.size());
    const uint8_t* m = mask.ptr<uint8_t>(y);
    int x = 0;
    while (x < cols_) {
      while (x < cols_ && !m[x]) ++x;
      if (x >= cols_) break;
      const int x0 = x;
      while (x < cols_ && m[x]) ++x;
      const int id = static_cast<int>(runs_.size());
      runs_.push_back({y, x0, x - 1, id});
      parent_.push_back(id);
      // 8-connected to the previous row's runs that overlap [x0 - 1, x].
      for (int j = prev_begin; j < prev_end; ++j) {
        const Run& r = runs_[j];
        if (r.x1 < x0 - 1) continue;
        if (r.x0 > x) break;
        const int a = Find(id), b = Find(j);
        if (a != b) parent_[std::max(a, b)] = std::min(a, b);
      }
    }
    prev_begin = row_start_[y];
    prev_end = static_cast<int>(runs_.size());
  }
  row_start_[rows_] = static_cast<int>(runs_.size());
  // Compact labels in order of first appearance.
  std::vector<int> compact(runs_.size(), -1);
  count_ = 0;
  for (size_t i = 0; i < runs_.size(); ++i) {
    const int root = Find(static_cast<int>(i));
    if (compact[root] < 0) compact[root] = count_++;
    runs_[i].label = compact[root];
  }
}

int BlobRuns::LabelAt(int x, int y) const {
  if (y < 0 || y >= rows_ || x < 0 || x >= cols_) return -1;
  int lo = row_start_[y], hi = row_start_[y + 1];
  while (lo < hi) {  // the first run ending at or after x
    const int mid = (lo + hi) / 2;
    if (runs_[mid].x1 < x) lo = mid + 1;
    else hi = mid;
  }
  if (lo < row_start_[y + 1] && runs_[lo].x0 <= x) return runs_[lo].label;
  return -1;
}

void BlobRuns::CountInside(int label, const Quad& q, int* coloured, int* total) const {
  *coloured = 0, *total = 0;
  double y0 = 1e300, y1 = -1e300;
  for (const auto& p : q) y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  for (int y = std::max(0, static_cast<int>(std::ceil(y0))); y <= std::min(rows_ - 1, static_cast<int>(std::floor(y1))); ++y) {
    int xl = 0, xr = 0;
    if (!RowSpan(q, y, cols_, &xl, &xr)) continue;
    *total += xr - xl + 1;
    for (int j = row_start_[y]; j < row_start_[y + 1]; ++j) {
      const Run& r = runs_[j];
      if (r.label != label || r.x1 < xl || r.x0 > xr) continue;
      *coloured += std::min(r.x1, xr) - std::max(r.x0, xl) + 1;
    }
  }
}

void FindColourCandidates(const CoarseMaps& maps, Colour colour, const DetectorOptions& options, int margin,
                          double min_area_coarse, size_t max_candidates, ColourWorkspace* ws,
                          std::vector<ColourCandidate>* out) {
  out->clear();
  // Thin, blurred bars lose a pixel here and there: close such gaps before the blobs are cut.
  if (ws->kernel.empty()) ws->kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3));
  cv::morphologyEx(maps.grow[colour], ws->closed, cv::MORPH_CLOSE, ws->kernel);
  ws->blobs.Build(ws->closed);
  const int n = ws->blobs.count();
  ws->area.assign(n, 0), ws->seeded.assign(n, 0);
  ws->x0.assign(n, 1 << 30), ws->y0.assign(n, 1 << 30), ws->x1.assign(n, -1), ws->y1.assign(n, -1);
  // Hysteresis: a blob counts when one of its pixels reaches the seed chroma.
  const int seed = static_cast<int>(std::ceil(options.min_chroma_seed * 255.0));
  const cv::Mat& chroma = maps.chroma[colour];
  for (const BlobRuns::Run& r : ws->blobs.runs()) {
    const int l = r.label;
    ws->area[l] += r.x1 - r.x0 + 1;
    ws->x0[l] = std::min(ws->x0[l], r.x0), ws->x1[l] = std::max(ws->x1[l], r.x1);
    ws->y0[l] = std::min(ws->y0[l], r.y), ws->y1[l] = std::max(ws->y1[l], r.y);
    if (ws->seeded[l]) continue;
    const uint8_t* c = chroma.ptr<uint8_t>(r.y);
    for (int x = r.x0; x <= r.x1; ++x) {
      if (c[x] >= seed) {
        ws->seeded[l] = 1;
        break;
      }
    }
  }
  ws->by_area.clear();
  for (int i = 0; i < n; ++i) {
    if (ws->seeded[i] && ws->area[i] >= min_area_coarse) ws->by_area.emplace_back(ws->area[i], i);
  }
  std::sort(ws->by_area.begin(), ws->by_area.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first > b.first : a.second < b.second;
  });
  const int rows = ws->closed.rows, cols = ws->closed.cols;
  for (const auto& [area, label] : ws->by_area) {
    if (out->size() >= max_candidates) break;
    ColourCandidate c;
    c.colour = colour;
    c.label = label;
    c.area = area;
    c.box = cv::Rect(ws->x0[label], ws->y0[label], ws->x1[label] - ws->x0[label] + 1, ws->y1[label] - ws->y0[label] + 1);
    c.touches_border = c.box.x < margin || c.box.y < margin || c.box.x + c.box.width > cols - margin ||
                       c.box.y + c.box.height > rows - margin;
    for (const BlobRuns::Run& r : ws->blobs.runs()) {
      if (r.label != label) continue;
      c.outline.emplace_back(r.x0, r.y);
      if (r.x1 != r.x0) c.outline.emplace_back(r.x1, r.y);
    }
    c.has_quad = c.outline.size() >= 4 && QuadFromContour(c.outline, options.poly_epsilon_ratio, &ws->hull, &ws->poly, &c.quad) &&
                 IsPlausibleRectangle(c.quad, options);
    if (c.has_quad) {
      int coloured = 0, total = 0;
      ws->blobs.CountInside(label, c.quad, &coloured, &total);
      c.band_fill = total > 0 ? static_cast<double>(coloured) / total : 1.0;
      ws->blobs.CountInside(label, ScaleQuad(c.quad, 0.5), &coloured, &total);
      c.centre_fill = total > 0 ? static_cast<double>(coloured) / total : 1.0;
    }
    c.frame_like = c.has_quad && c.band_fill <= options.max_band_fill && c.centre_fill <= options.max_centre_fill;
    out->push_back(std::move(c));
  }
}

}  // namespace imav::detector
