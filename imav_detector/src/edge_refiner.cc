#include "imav_detector/edge_refiner.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace imav::detector {
namespace {

// n . x = c with |n| = 1, fitted by total least squares; the variances describe the fitted line's
// offset at the centroid and its angle, from the scatter of the points about it.
struct Line {
  Eigen::Vector2d n, dir, centroid;
  double c = 0.0;
  double var_offset = 0.0, var_angle = 0.0;
  double rms = 0.0;
  double t_min = 0.0, t_max = 0.0;  // extent of the points along dir
  int count = 0;
};

bool FitLineOnce(const std::vector<Eigen::Vector2d>& pts, const std::vector<char>& use, double point_sigma, Line* line) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  int m = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    if (use[i]) mean += pts[i], ++m;
  }
  if (m < 3) return false;
  mean /= m;
  double sxx = 0.0, sxy = 0.0, syy = 0.0;
  for (size_t i = 0; i < pts.size(); ++i) {
    if (!use[i]) continue;
    const Eigen::Vector2d d = pts[i] - mean;
    sxx += d.x() * d.x(), sxy += d.x() * d.y(), syy += d.y() * d.y();
  }
  // Principal axis of the 2x2 scatter matrix, in closed form.
  const double theta = 0.5 * std::atan2(2.0 * sxy, sxx - syy);
  line->dir = Eigen::Vector2d(std::cos(theta), std::sin(theta));
  line->n = Eigen::Vector2d(-line->dir.y(), line->dir.x());
  line->centroid = mean;
  line->c = line->n.dot(mean);
  double ss = 0.0, tt = 0.0;
  line->t_min = 1e300, line->t_max = -1e300;
  for (size_t i = 0; i < pts.size(); ++i) {
    if (!use[i]) continue;
    const double d = line->n.dot(pts[i]) - line->c, t = line->dir.dot(pts[i] - mean);
    ss += d * d, tt += t * t;
    line->t_min = std::min(line->t_min, t), line->t_max = std::max(line->t_max, t);
  }
  line->count = m;
  line->rms = std::sqrt(ss / m);
  if (tt <= 0.0) return false;
  // The scatter about the line, but never below the edge locator's own precision.
  const double s2 = std::max(ss / std::max(1, m - 2), point_sigma * point_sigma);
  line->var_offset = s2 / m;
  line->var_angle = s2 / tt;
  return true;
}

// Counts the points within `gate` of the line through a and b.
int CountNear(const std::vector<Eigen::Vector2d>& pts, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
              double gate) {
  const Eigen::Vector2d d = b - a;
  const double len = d.norm();
  if (len < 1e-9) return 0;
  const Eigen::Vector2d n(-d.y() / len, d.x() / len);
  int count = 0;
  for (const auto& p : pts) count += std::abs(n.dot(p - a)) <= gate;
  return count;
}

// Robust fit: the pair of points whose line has most points within `gate` (all pairs for few
// points, two fixed strides for many: deterministic), then total least squares on those points,
// gated once more.
bool FitLine(const std::vector<Eigen::Vector2d>& pts, double gate, double point_sigma, std::vector<char>* in,
             Line* line) {
  const int m = static_cast<int>(pts.size());
  if (m < 3) return false;
  int best = -1, bi = 0, bj = 1;
  auto consider = [&](int i, int j) {
    const int c = CountNear(pts, pts[i], pts[j], gate);
    if (c > best) best = c, bi = i, bj = j;
  };
  if (m <= 32) {
    for (int i = 0; i < m; ++i) {
      for (int j = i + 1; j < m; ++j) consider(i, j);
    }
  } else {
    for (int i = 0; i < m; ++i) consider(i, (i + m / 2) % m), consider(i, (i + m / 3) % m);
  }
  std::vector<char>& use = *in;
  use.assign(pts.size(), 0);
  const Eigen::Vector2d d = (pts[bj] - pts[bi]).normalized();
  const Eigen::Vector2d n(-d.y(), d.x());
  for (int i = 0; i < m; ++i) use[i] = std::abs(n.dot(pts[i] - pts[bi])) <= gate;
  if (!FitLineOnce(pts, use, point_sigma, line)) return false;
  for (int i = 0; i < m; ++i) use[i] = std::abs(line->n.dot(pts[i]) - line->c) <= gate;
  return FitLineOnce(pts, use, point_sigma, line);
}

bool Intersect(const Line& a, const Line& b, Eigen::Vector2d* p) {
  Eigen::Matrix2d N;
  N << a.n.transpose(), b.n.transpose();
  if (std::abs(N.determinant()) < std::sin(20.0 * M_PI / 180.0)) return false;  // nearly parallel
  *p = N.inverse() * Eigen::Vector2d(a.c, b.c);
  return p->allFinite();
}

// One-sigma radius of the intersection of a and b at p, from both lines' uncertainty.
double CornerSigma(const Line& a, const Line& b, const Eigen::Vector2d& p) {
  const double ta = a.dir.dot(p - a.centroid), tb = b.dir.dot(p - b.centroid);
  Eigen::Matrix2d N;
  N << a.n.transpose(), b.n.transpose();
  const Eigen::Matrix2d Ninv = N.inverse();
  const Eigen::Vector2d var(a.var_offset + ta * ta * a.var_angle, b.var_offset + tb * tb * b.var_angle);
  const Eigen::Matrix2d cov = Ninv * var.asDiagonal() * Ninv.transpose();
  return std::sqrt(0.5 * cov.trace());
}

// Locates the frame's outer edge on one normal profile: from outside (t = +r) inwards, the first
// crossing of the level half-way between the outside and the band. False without a clear step.
bool EdgeOnProfile(const cv::Mat& rgb, Colour colour, const Eigen::Vector2d& p, const Eigen::Vector2d& out_dir,
                   int r, double min_contrast, double* t_edge) {
  constexpr int kMaxLen = 64;
  double v[kMaxLen];
  const int len = 2 * r + 1;
  double lo = 1e300, hi = -1e300;
  for (int i = 0; i < len; ++i) {
    const double t = r - i;
    const Eigen::Vector2d q = p + t * out_dir;
    v[i] = OpponentAt(rgb, colour, q.x(), q.y());
    if (t > 0.0) lo = std::min(lo, v[i]);
    if (t <= 0.0) hi = std::max(hi, v[i]);
  }
  if (hi - lo < min_contrast) return false;
  const double mid = 0.5 * (lo + hi);
  for (int i = 1; i < len; ++i) {
    if (v[i] < mid) continue;
    if (v[i - 1] >= mid) return false;  // the outermost sample is already inside the band
    // A clean step: one more sample inside stays up, one more outside stays down (noise rarely does).
    if ((i + 1 < len && v[i + 1] < mid) || (i >= 2 && v[i - 2] >= mid)) return false;
    *t_edge = (r - (i - 1)) - (mid - v[i - 1]) / (v[i] - v[i - 1]);
    return true;
  }
  return false;
}

}  // namespace

bool UndistortedQuad(const std::vector<cv::Point>& coarse_outline, int scale, const CameraModel& camera,
                     double epsilon_ratio, RefineWorkspace* ws, Quad* ideal) {
  ws->outline.clear();
  for (const cv::Point& p : coarse_outline) {
    Eigen::Vector2d u;
    const Eigen::Vector2d full((p.x + 0.5) * scale - 0.5, (p.y + 0.5) * scale - 0.5);  // centre of the bin
    if (!camera.UndistortPixel(full, &u)) return false;
    ws->outline.emplace_back(static_cast<float>(u.x()), static_cast<float>(u.y()));
  }
  cv::convexHull(ws->outline, ws->hull);
  if (ws->hull.size() < 4) return false;
  const double perimeter = cv::arcLength(ws->hull, true);
  for (const double f : {1.0, 0.6, 1.5, 0.35, 2.2}) {
    cv::approxPolyDP(ws->hull, ws->poly, f * epsilon_ratio * perimeter, true);
    if (ws->poly.size() != 4) continue;
    for (int k = 0; k < 4; ++k) (*ideal)[k] = cv::Point2d(ws->poly[k].x, ws->poly[k].y);
    *ideal = OrderQuad(*ideal);
    return true;
  }
  return false;
}

bool RefineCorners(const cv::Mat& rgb, Colour colour, const CameraModel& camera, const Quad& coarse_ideal,
                   double max_shift_px, double min_contrast, const DetectorOptions& options, RefineWorkspace* ws, RefinedCorners* out) {
  std::array<Eigen::Vector2d, 4> ideal;
  for (int k = 0; k < 4; ++k) ideal[k] = Eigen::Vector2d(coarse_ideal[k].x, coarse_ideal[k].y);
  // The first pass searches as far as the coarse grid can be off; the second, around the first's lines.
  const int radii[2] = {2 * options.coarse_scale + 3, 3};
  std::array<Line, 4> lines;
  double support = 0.0;
  for (int pass = 0; pass < 2; ++pass) {
    support = 0.0;
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector2d a = ideal[k], b = ideal[(k + 1) % 4];
      const double length = (b - a).norm();
      if (!(length > 4.0)) return false;
      const Eigen::Vector2d dir = (b - a) / length;
      const Eigen::Vector2d outward(dir.y(), -dir.x());  // clockwise on the screen: inside is to the right
      // The first pass reaches past the coarse corners (they can be off by a few pixels, and the
      // door's bottom side has edges only at its ends); the second stays clear of the corners.
      const double end_margin = pass == 0 ? -static_cast<double>(radii[0]) : std::max(1.0, 0.02 * length);
      // Every half pixel: the door's bottom side has edges only under its two narrow bars.
      const int n = std::clamp(static_cast<int>(2.0 * (length - 2.0 * end_margin)), 8, options.max_samples_per_side);
      ws->points.clear();
      for (int j = 0; j < n; ++j) {
        const Eigen::Vector2d q = a + (end_margin + (length - 2.0 * end_margin) * (j + 0.5) / n) * dir;
        const Eigen::Vector2d p = camera.DistortPixel(q);
        const Eigen::Vector2d step = camera.DistortPixel(q + outward) - p;  // the lens's local scale
        const double stretch = step.norm();
        if (!(stretch > 0.0)) continue;
        double t = 0.0;
        if (!EdgeOnProfile(rgb, colour, p, step / stretch, radii[pass], min_contrast, &t)) continue;
        // Back to undistorted pixels through the lens's local linearisation: its second-order
        // error is negligible over the few pixels searched.
        ws->points.push_back(q + (t / stretch) * outward);
      }
      if (!FitLine(ws->points, options.max_line_residual_px, options.edge_point_sigma_px, &ws->inlier, &lines[k])) return false;
      if (lines[k].t_max - lines[k].t_min < options.min_side_support * length) return false;
      support += static_cast<double>(lines[k].count) / n / 4.0;
    }
    std::array<Eigen::Vector2d, 4> next;
    for (int k = 0; k < 4; ++k) {
      if (!Intersect(lines[(k + 3) % 4], lines[k], &next[k])) return false;
    }
    ideal = next;
  }

  Quad refined;
  double ss = 0.0;
  int count = 0;
  for (int k = 0; k < 4; ++k) {
    out->undistorted[k] = ideal[k];
    out->raw[k] = camera.DistortPixel(ideal[k]);
    refined[k] = cv::Point2d(ideal[k].x(), ideal[k].y());
    if (!out->raw[k].allFinite() || !camera.InImage(out->raw[k], options.border_margin_px)) return false;
    if ((ideal[k] - Eigen::Vector2d(coarse_ideal[k].x, coarse_ideal[k].y)).norm() > max_shift_px) return false;
    // Uncertainty in raw pixels: the undistorted one through the local Jacobian of the distortion.
    const double sigma_ideal = CornerSigma(lines[(k + 3) % 4], lines[k], ideal[k]);
    const Eigen::Vector2d du = camera.DistortPixel(ideal[k] + Eigen::Vector2d(1e-3, 0.0)) - out->raw[k];
    const Eigen::Vector2d dv = camera.DistortPixel(ideal[k] + Eigen::Vector2d(0.0, 1e-3)) - out->raw[k];
    const double scale = std::sqrt(std::abs(du.x() * dv.y() - du.y() * dv.x())) / 1e-3;
    out->sigma_px[k] = std::max(options.min_corner_sigma_px, sigma_ideal * scale);
    ss += lines[k].rms * lines[k].rms * lines[k].count;
    count += lines[k].count;
  }
  if (!IsConvex(refined) || QuadArea(refined) <= 0.0) return false;
  out->support = support;
  out->residual_px = std::sqrt(ss / std::max(1, count));
  return true;
}

}  // namespace imav::detector
