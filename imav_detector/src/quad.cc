#include "imav_detector/quad.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace imav::detector {
namespace {

double Cross(const cv::Point2d& a, const cv::Point2d& b) { return a.x * b.y - a.y * b.x; }

}  // namespace

double QuadArea(const Quad& q) {
  double s = 0.0;
  for (int i = 0; i < 4; ++i) s += Cross(q[i], q[(i + 1) % 4]);
  return 0.5 * s;
}

bool IsConvex(const Quad& q) {
  int positive = 0, negative = 0;
  for (int i = 0; i < 4; ++i) {
    const double c = Cross(q[(i + 1) % 4] - q[i], q[(i + 2) % 4] - q[(i + 1) % 4]);
    if (c > 0.0) ++positive;
    if (c < 0.0) ++negative;
  }
  return positive == 4 || negative == 4;
}

Quad OrderQuad(const Quad& q) {
  Quad cw = q;
  if (QuadArea(cw) < 0.0) std::reverse(cw.begin(), cw.end());
  int top = 0;
  double best = 1e300;
  for (int i = 0; i < 4; ++i) {
    const double mid_v = cw[i].y + cw[(i + 1) % 4].y;
    if (mid_v < best) {
      best = mid_v;
      top = i;
    }
  }
  Quad out;
  for (int i = 0; i < 4; ++i) out[i] = cw[(top + i) % 4];
  return out;
}

bool QuadFromContour(const std::vector<cv::Point>& contour, double epsilon_ratio, std::vector<cv::Point>* hull,
                     std::vector<cv::Point>* poly, Quad* quad) {
  cv::convexHull(contour, *hull);
  if (hull->size() < 4) return false;
  const double perimeter = cv::arcLength(*hull, true);
  // The hull of a distorted or noisy rectangle needs a tolerance near the nominal one: try a few.
  for (const double f : {1.0, 0.6, 1.5, 0.35, 2.2}) {
    cv::approxPolyDP(*hull, *poly, f * epsilon_ratio * perimeter, true);
    if (poly->size() == 4) {
      for (int i = 0; i < 4; ++i) (*quad)[i] = cv::Point2d((*poly)[i].x, (*poly)[i].y);
      *quad = OrderQuad(*quad);
      return true;
    }
  }
  return false;
}

bool IsPlausibleRectangle(const Quad& q, const DetectorOptions& options) {
  if (!IsConvex(q)) return false;
  double shortest = 1e300, longest = 0.0;
  for (int i = 0; i < 4; ++i) {
    const cv::Point2d a = q[(i + 3) % 4] - q[i], b = q[(i + 1) % 4] - q[i];
    const double la = std::hypot(a.x, a.y), lb = std::hypot(b.x, b.y);
    if (la <= 0.0 || lb <= 0.0) return false;
    const double angle = std::acos(std::clamp(a.dot(b) / (la * lb), -1.0, 1.0)) * 180.0 / M_PI;
    if (angle < options.min_corner_angle_deg || angle > options.max_corner_angle_deg) return false;
    shortest = std::min(shortest, lb);
    longest = std::max(longest, lb);
  }
  return longest <= options.max_aspect * shortest;
}

double QuadIou(const Quad& a, const Quad& b) {
  cv::Point2f pa[4], pb[4];
  for (int i = 0; i < 4; ++i) {
    pa[i] = cv::Point2f(static_cast<float>(a[i].x), static_cast<float>(a[i].y));
    pb[i] = cv::Point2f(static_cast<float>(b[i].x), static_cast<float>(b[i].y));
  }
  // Headers on stack arrays, only the area asked for: no allocation.
  const double overlap = cv::intersectConvexConvex(cv::Mat(4, 1, CV_32FC2, pa), cv::Mat(4, 1, CV_32FC2, pb),
                                                   cv::noArray(), true);
  const double uni = std::abs(QuadArea(a)) + std::abs(QuadArea(b)) - overlap;
  return uni > 0.0 && overlap > 0.0 ? overlap / uni : 0.0;
}

bool InsideQuad(const Quad& q, const cv::Point2d& p) {
  for (int i = 0; i < 4; ++i) {
    if (Cross(q[(i + 1) % 4] - q[i], p - q[i]) < 0.0) return false;
  }
  return true;
}

Quad ScaleQuad(const Quad& q, double factor) {
  const cv::Point2d c = (q[0] + q[1] + q[2] + q[3]) * 0.25;
  Quad out;
  for (int i = 0; i < 4; ++i) out[i] = c + (q[i] - c) * factor;
  return out;
}

}  // namespace imav::detector
