#include "imav_detector/edge_refiner.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace imav::detector {
namespace {

// n . x = c with |n| = 1, fitted by total least squares; the variances describe the fitted line's
// offset at the centroid and its angle.
struct Line {
  Eigen::Vector2d n, dir, centroid;
  double c = 0.0;
  double var_offset = 0.0, var_angle = 0.0;
  double rms = 0.0;
  double t_min = 0.0, t_max = 0.0;  // extent of the inliers along dir
  int count = 0;
};

bool FitLineOnce(const std::vector<Eigen::Vector2d>& pts, const std::vector<char>& use, double point_sigma,
                 double inflation, Line* line) {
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
  const double theta = 0.5 * std::atan2(2.0 * sxy, sxx - syy);
  line->dir = Eigen::Vector2d(std::cos(theta), std::sin(theta));
  line->n = Eigen::Vector2d(-line->dir.y(), line->dir.x());
  line->centroid = mean;
  line->c = line->n.dot(mean);
  double ss = 0.0, tt = 0.0, lag1 = 0.0, previous = 0.0;
  bool has_previous = false;
  line->t_min = 1e300, line->t_max = -1e300;
  for (size_t i = 0; i < pts.size(); ++i) {
    if (!use[i]) continue;
    const double d = line->n.dot(pts[i]) - line->c, t = line->dir.dot(pts[i] - mean);
    ss += d * d, tt += t * t;
    if (has_previous) lag1 += d * previous;
    previous = d, has_previous = true;
    line->t_min = std::min(line->t_min, t), line->t_max = std::max(line->t_max, t);
  }
  line->count = m;
  line->rms = std::sqrt(ss / m);
  if (tt <= 0.0) return false;
  // The scatter about the line (never below the locator's own precision), inflated because
  // neighbouring profiles see the same blurred, noisy pixels, and by what the residuals show of
  // it: points in order along the side with lag-1 correlation rho (compression blocks, texture
  // under the edge) average like m (1 - rho) / (1 + rho) independent ones (an AR(1) sequence).
  const double rho = ss > 0.0 ? std::clamp(lag1 / ss, 0.0, 0.9) : 0.0;
  const double correlation = std::max(inflation, (1.0 + rho) / (1.0 - rho));
  const double s2 = std::max(ss / std::max(1, m - 2), point_sigma * point_sigma) * correlation;
  line->var_offset = s2 / m;
  line->var_angle = s2 / tt;
  return true;
}

int CountNear(const std::vector<Eigen::Vector2d>& pts, const Eigen::Vector2d& a, const Eigen::Vector2d& b, double gate) {
  const Eigen::Vector2d d = b - a;
  const double len = d.norm();
  if (len < 1e-9) return 0;
  const Eigen::Vector2d n(-d.y() / len, d.x() / len);
  int count = 0;
  for (const auto& p : pts) count += std::abs(n.dot(p - a)) <= gate;
  return count;
}

// Robust fit: the pair of points whose line has most points within `gate` (every pair for few
// points, two fixed strides for many: deterministic), then total least squares on those, gated again.
bool FitLine(const std::vector<Eigen::Vector2d>& pts, double gate, double point_sigma, double inflation,
             std::vector<char>* in, Line* line) {
  const int m = static_cast<int>(pts.size());
  if (m < 3) return false;
  int best = -1, bi = 0, bj = 1;
  auto consider = [&](int i, int j) {
    const int c = CountNear(pts, pts[i], pts[j], gate);
    if (c > best) best = c, bi = i, bj = j;
  };
  if (m <= 24) {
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
  if (!FitLineOnce(pts, use, point_sigma, inflation, line)) return false;
  for (int pass = 0; pass < 2; ++pass) {
    for (int i = 0; i < m; ++i) use[i] = std::abs(line->n.dot(pts[i]) - line->c) <= gate;
    if (!FitLineOnce(pts, use, point_sigma, inflation, line)) return false;
  }
  return true;
}

bool Intersect(const Line& a, const Line& b, Eigen::Vector2d* p) {
  Eigen::Matrix2d N;
  N << a.n.transpose(), b.n.transpose();
  if (std::abs(N.determinant()) < std::sin(20.0 * M_PI / 180.0)) return false;  // nearly parallel
  *p = N.inverse() * Eigen::Vector2d(a.c, b.c);
  return p->allFinite();
}

// One-sigma radius (per axis) of the intersection of a and b at p, from both lines' uncertainty.
double CornerSigma(const Line& a, const Line& b, const Eigen::Vector2d& p) {
  const double ta = a.dir.dot(p - a.centroid), tb = b.dir.dot(p - b.centroid);
  Eigen::Matrix2d N;
  N << a.n.transpose(), b.n.transpose();
  const Eigen::Matrix2d Ninv = N.inverse();
  const Eigen::Vector2d var(a.var_offset + ta * ta * a.var_angle, b.var_offset + tb * tb * b.var_angle);
  const Eigen::Matrix2d cov = Ninv * var.asDiagonal() * Ninv.transpose();
  return std::sqrt(0.5 * cov.trace());
}

// Linear RGB at a raw pixel position (bilinear).
Eigen::Vector3f LinearAt(const cv::Mat& rgb, const LinearLut& lut, const Eigen::Vector2d& p) {
  const double fu = std::floor(p.x()), fv = std::floor(p.y());
  const int x = std::clamp(static_cast<int>(fu), 0, rgb.cols - 2), y = std::clamp(static_cast<int>(fv), 0, rgb.rows - 2);
  const float ax = static_cast<float>(std::clamp(p.x() - x, 0.0, 1.0)), ay = static_cast<float>(std::clamp(p.y() - y, 0.0, 1.0));
  const uint8_t* r0 = rgb.ptr<uint8_t>(y) + 3 * x;
  const uint8_t* r1 = rgb.ptr<uint8_t>(y + 1) + 3 * x;
  Eigen::Vector3f out;
  for (int c = 0; c < 3; ++c) {
    const float top = (1 - ax) * lut.v[r0[c]] + ax * lut.v[r0[3 + c]];
    const float bottom = (1 - ax) * lut.v[r1[c]] + ax * lut.v[r1[3 + c]];
    out[c] = (1 - ay) * top + ay * bottom;
  }
  return out;
}

bool Fail(RefinedCorners* out, const char* why) {
  out->failure = why;
  return false;
}

float Median(std::vector<float>* v) {
  if (v->empty()) return 0.0f;
  auto mid = v->begin() + static_cast<long>(v->size() / 2);
  std::nth_element(v->begin(), mid, v->end());
  return *mid;
}

}  // namespace

void ProjectedImage::Reset(const cv::Mat& rgb, const LinearLut* lut, const Eigen::Vector3f& dir) {
  rgb_ = &rgb, lut_ = lut, dir_ = dir;
  if (w_ != rgb.cols || h_ != rgb.rows) {
    w_ = rgb.cols, h_ = rgb.rows;
    value_.assign(static_cast<size_t>(w_) * h_, 0.0f);
    stamp_.assign(static_cast<size_t>(w_) * h_, 0u);
    current_ = 0;
  }
  if (++current_ == 0) {  // wrapped: forget everything
    std::fill(stamp_.begin(), stamp_.end(), 0u);
    current_ = 1;
  }
}

float ProjectedImage::At(int u, int v) {
  u = std::clamp(u, 0, w_ - 1), v = std::clamp(v, 0, h_ - 1);
  const size_t i = static_cast<size_t>(v) * w_ + u;
  if (stamp_[i] != current_) {
    const uint8_t* p = rgb_->ptr<uint8_t>(v) + 3 * u;
    value_[i] = dir_.x() * lut_->v[p[0]] + dir_.y() * lut_->v[p[1]] + dir_.z() * lut_->v[p[2]];
    stamp_[i] = current_;
  }
  return value_[i];
}

float ProjectedImage::Bilinear(double u, double v) {
  const double fu = std::floor(u), fv = std::floor(v);
  const int x = static_cast<int>(fu), y = static_cast<int>(fv);
  const float ax = static_cast<float>(u - fu), ay = static_cast<float>(v - fv);
  const float top = (1.0f - ax) * At(x, y) + ax * At(x + 1, y);
  const float bottom = (1.0f - ax) * At(x, y + 1) + ax * At(x + 1, y + 1);
  return (1.0f - ay) * top + ay * bottom;
}

bool BlobRef::Has(double u, double v) const {
  const int x = static_cast<int>(std::floor((u + 0.5) / scale)), y = static_cast<int>(std::floor((v + 0.5) / scale));
  return blobs->LabelAt(x, y) == label;
}

bool UndistortedQuad(const std::vector<cv::Point>& coarse_outline, int scale, const CameraModel& camera,
                     double epsilon_ratio, RefineWorkspace* ws, Quad* ideal) {
  // The frame's corners are extreme points of its outline with or without the lens's distortion:
  // undistort the coarse hull's points only.
  cv::convexHull(coarse_outline, ws->coarse_hull);
  ws->outline.clear();
  for (const cv::Point& p : ws->coarse_hull) {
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

FrameColours EstimateColours(const cv::Mat& binned, const BlobRuns& blobs, int label, const Quad& q, const LinearLut& lut,
                             const cv::Mat& chroma, int seed_chroma) {
  FrameColours fc;
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  const Quad outer = ScaleQuad(q, 1.4), ring_in = ScaleQuad(q, 1.12), centre = ScaleQuad(q, 0.6);
  for (const auto& p : outer) x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
  const int u0 = std::max(0, static_cast<int>(std::floor(x0))), u1 = std::min(binned.cols - 1, static_cast<int>(std::ceil(x1)));
  const int v0 = std::max(0, static_cast<int>(std::floor(y0))), v1 = std::min(binned.rows - 1, static_cast<int>(std::ceil(y1)));
  // A grid of about 1500 pixels over the box: medians need no more.
  const int stride = std::max(1, static_cast<int>(std::sqrt((u1 - u0 + 1.0) * (v1 - v0 + 1.0) / 1500.0)));
  std::vector<float> paint[3], opening[3], wall[3];
  for (int v = v0; v <= v1; v += stride) {
    const uint8_t* px = binned.ptr<uint8_t>(v);
    const uint8_t* ch = chroma.ptr<uint8_t>(v);
    for (int u = u0; u <= u1; u += stride) {
      const cv::Point2d p(u, v);
      std::vector<float>* dst = nullptr;
      if (blobs.LabelAt(u, v) == label) {
        if (ch[u] >= seed_chroma) dst = paint;
      } else if (InsideQuad(centre, p)) {
        dst = opening;
      } else if (InsideQuad(outer, p) && !InsideQuad(ring_in, p)) {
        dst = wall;
      }
      if (!dst) continue;
      for (int c = 0; c < 3; ++c) dst[c].push_back(lut.v[px[3 * u + c]]);
    }
  }
  for (int c = 0; c < 3; ++c) {
    fc.paint[c] = Median(&paint[c]);
    fc.opening[c] = Median(&opening[c]);
    fc.wall[c] = Median(&wall[c]);
  }
  const Eigen::Vector3f pw = fc.paint - fc.wall;
  Eigen::Vector3f po = fc.paint - fc.opening;
  Eigen::Vector3f d = pw;
  if (!opening[0].empty() && po.norm() > 1e-3f) {
    po.normalize();
    const Eigen::Vector3f ortho = pw - pw.dot(po) * po;
    if (ortho.norm() >= 0.35f * pw.norm()) d = ortho, fc.separates_opening = true;
  }
  if (d.norm() < 1e-6f) return fc;
  fc.dir = d.normalized();
  fc.outside = fc.dir.dot(fc.wall);
  fc.inside = fc.dir.dot(fc.paint);
  return fc;
}

namespace {

// The first crossing, from outside (f[0], t = +radius) inwards, of the level half-way between the
// outside (the mean of the three outermost samples) and `hi`, the band's level, on samples one
// pixel apart; refined with one more sample half a pixel finer. False without a clean step of at
// least `min_contrast`. The edge's blur from its slope: a Gaussian step of height h has slope
// h / (sqrt(2 pi) sigma).
template <typename Sampler>
bool CrossingToLevel(const float* f, int radius, float hi, float min_contrast, Sampler&& at, double* t_edge, double* blur) {
  const int len = 2 * radius + 1;
  const float lo = (f[0] + f[1] + f[2]) / 3.0f;
  if (hi - lo < min_contrast) return false;
  const float mid = 0.5f * (lo + hi);
  int cross = -1;
  for (int i = 1; i < len; ++i) {
    if (f[i] >= mid) {
      cross = i;
      break;
    }
  }
  if (cross < 1) return false;
  // A clean step: the next sample inside stays up, the one before the last outside stays down.
  if ((cross + 1 < len && f[cross + 1] < mid) || (cross >= 2 && f[cross - 2] >= mid)) return false;
  const double t_out = radius - (cross - 1);
  const float half = at(t_out - 0.5);
  if (half >= mid) {
    *t_edge = t_out - 0.5 * (mid - f[cross - 1]) / std::max(1e-9f, half - f[cross - 1]);
  } else {
    *t_edge = t_out - 0.5 - 0.5 * (mid - half) / std::max(1e-9f, f[cross] - half);
  }
  const double slope = std::max(1e-9, static_cast<double>(f[cross] - f[cross - 1]));
  *blur = (hi - lo) / (2.5066 * slope);
  return true;
}

// The same with the inside's level the mean of the three innermost samples.
template <typename Sampler>
bool CrossingOnProfile(const float* f, int radius, float min_contrast, Sampler&& at, double* t_edge, double* blur) {
  const int len = 2 * radius + 1;
  const float hi = (f[len - 1] + f[len - 2] + f[len - 3]) / 3.0f;
  return CrossingToLevel(f, radius, hi, min_contrast, at, t_edge, blur);
}

}  // namespace

bool RefineCorners(const cv::Mat& rgb, const LinearLut& lut, const FrameColours& colours, const BlobRef& blob,
                   const CameraModel& camera, const Quad& coarse_ideal, double max_shift_px, double px_scale,
                   const DetectorOptions& options, RefineWorkspace* ws, RefinedCorners* out) {
  const float frame_contrast = std::abs(colours.inside - colours.outside);
  if (frame_contrast < options.min_edge_contrast) return Fail(out, "the frame's colour contrast is too low");
  ws->projected.Reset(rgb, &lut, colours.dir);
  std::array<Eigen::Vector2d, 4> ideal;
  for (int k = 0; k < 4; ++k) ideal[k] = Eigen::Vector2d(coarse_ideal[k].x, coarse_ideal[k].y);
  const int radius = static_cast<int>(std::lround(options.profile_radius_px * px_scale));
  const int len = 2 * radius + 1;
  const double gate = options.max_line_residual_px * px_scale;
  std::array<Line, 4> lines;
  std::array<double, 4> near_start{}, near_end{};  // distance of the nearest inlier to each end of a side
  std::array<double, 4> side_blur{}, spacing{}, kept{};
  std::array<int, 4> count_n{};
  std::array<bool, 4> open{};  // a side without a band (the door's bottom): measured at its bars' ends
  // Samples one profile (raw position p, unit direction nd, t > 0 outwards) into ws->samples.
  auto sample = [&](const Eigen::Vector2d& p, const Eigen::Vector2d& nd) {
    const size_t first = ws->samples.size();
    for (int i = 0; i < len; ++i) {
      const double t = radius - i;
      ws->samples.push_back(ws->projected.Bilinear(p.x() + t * nd.x(), p.y() + t * nd.y()));
    }
    return first;
  };
  for (int pass = 0; pass < 2; ++pass) {
    // 1. Every side's profiles where the band is (an edge point needs the blob just inside it).
    std::array<std::vector<Profile>, 4> profiles;
    ws->samples.clear();
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector2d a = ideal[k], b = ideal[(k + 1) % 4];
      const double length = (b - a).norm();
      if (!(length > 4.0)) return Fail(out, "a side shorter than 4 px");
      const Eigen::Vector2d dir = (b - a) / length;
      const Eigen::Vector2d outward(dir.y(), -dir.x());  // clockwise on the screen: inside is to the right
      // Right up to the corners: the door's bottom side has edges only at its two bars' ends.
      const double end_margin = pass == 0 ? -1.0 : 0.25;
      const int n = std::clamp(static_cast<int>(length - 2.0 * end_margin), 8, options.max_samples_per_side);
      count_n[k] = n;
      spacing[k] = (length - 2.0 * end_margin) / n;
      for (int j = 0; j < n; ++j) {
        Profile pr;
        pr.s = end_margin + (length - 2.0 * end_margin) * (j + 0.5) / n;
        pr.q = a + pr.s * dir;
        pr.p = camera.DistortPixel(pr.q);
        const Eigen::Vector2d step = camera.DistortPixel(pr.q + outward) - pr.p;  // the lens's local scale
        pr.stretch = step.norm();
        if (!(pr.stretch > 0.0)) continue;
        pr.nd = step / pr.stretch;
        bool band = false;
        for (const double depth : {1.5, 3.0, 4.5}) band = band || blob.Has(pr.p.x() - depth * pr.nd.x(), pr.p.y() - depth * pr.nd.y());
        if (!band) continue;
        pr.first = sample(pr.p, pr.nd);
        profiles[k].push_back(pr);
      }
      kept[k] = static_cast<double>(profiles[k].size()) / n;
      if (pass == 0) {
        // No band along the side's middle half, only near its ends: the bars beside it end there.
        bool middle = false;
        for (const Profile& pr : profiles[k]) middle = middle || (pr.s > 0.25 * length && pr.s < 0.75 * length);
        open[k] = kept[k] < 0.4 && !middle;
      }
    }
    int open_sides = 0;
    for (int k = 0; k < 4; ++k) open_sides += open[k];
    if (open_sides > 1) return Fail(out, "more than one side has no band");

    // 2. The banded sides' edge points and lines.
    auto finish_side = [&](int k, double length) -> bool {
      if (ws->points.size() < 3) return Fail(out, "a side has fewer than 3 edge points");
      std::vector<float> blur(ws->blur.begin(), ws->blur.end());
      side_blur[k] = Median(&blur);
      // Profiles closer than the blur's reach share noise: inflate their scatter. A side without a
      // band is measured at its two bars' ends: their points are two measurements, not many.
      const double inflation = open[k] ? std::max(1.0, 0.5 * static_cast<double>(ws->points.size()))
                                       : std::max(1.0, 2.0 * side_blur[k] / std::max(0.5, spacing[k]));
      // A bar's end on the floor: the step runs along the bar, where the floor's shading and the
      // blur smear it; its crossing is not better than half the blur.
      const double point_sigma = open[k] ? std::max(options.edge_point_sigma_px, 0.5 * side_blur[k]) : options.edge_point_sigma_px;
      if (!FitLine(ws->points, gate, point_sigma, inflation, &ws->inlier, &lines[k])) {
        return Fail(out, "no line fits a side's edge points");
      }
      if (!open[k] && lines[k].t_max - lines[k].t_min < options.min_side_support * length) {
        return Fail(out, "a side's edge points span too little of it");
      }
      near_start[k] = near_end[k] = 1e300;
      for (size_t i = 0; i < ws->points.size(); ++i) {
        if (!ws->inlier[i]) continue;
        near_start[k] = std::min(near_start[k], ws->along[i]);
        near_end[k] = std::min(near_end[k], length - ws->along[i]);
      }
      return true;
    };
    for (int k = 0; k < 4; ++k) {
      if (open[k]) continue;
      const Eigen::Vector2d a = ideal[k], b = ideal[(k + 1) % 4];
      const double length = (b - a).norm();
      const Eigen::Vector2d outward((b - a).y() / length, -(b - a).x() / length);
      ws->points.clear(), ws->along.clear(), ws->blur.clear(), ws->contrast.clear();
      const size_t np = profiles[k].size();
      if (np < 3) return Fail(out, "a side has fewer than 3 edge points");
      // The band's sign: whether it rises above the outside or dips below it (outside may be the
      // wall or the ground), by the profiles' median.
      {
        std::vector<float> up, down;
        for (const Profile& pr : profiles[k]) {
          const float* f = &ws->samples[pr.first];
          const float lo = (f[0] + f[1] + f[2]) / 3.0f;
          float mx = -1e30f, mn = 1e30f;
          for (int i = radius + 1; i + 1 < len; ++i) {
            const float m3 = (f[i - 1] + f[i] + f[i + 1]) / 3.0f;
            mx = std::max(mx, m3), mn = std::min(mn, m3);
          }
          up.push_back(mx - lo), down.push_back(lo - mn);
        }
        const float sign = Median(&up) >= Median(&down) ? 1.0f : -1.0f;
        for (const Profile& pr : profiles[k]) {
          float* f = &ws->samples[pr.first];
          for (int i = 0; i < len; ++i) f[i] *= sign;
        }
        ws->sign = sign;
      }
      const float sign = ws->sign;
      // The band's level, per third of the side: the peak of the median profile inside the edge
      // (a plateau where the band is wide; where the opening looks like the band, it continues).
      constexpr int kSegments = 3;
      float band_level[kSegments];
      for (int g = 0; g < kSegments; ++g) {
        const size_t j0 = np * g / kSegments, j1 = std::max(j0 + 1, np * (g + 1) / kSegments);
        float peak = -1e30f;
        std::vector<float> column;
        for (int i = radius; i < len; ++i) {
          column.clear();
          for (size_t j = j0; j < j1 && j < np; ++j) column.push_back(ws->samples[profiles[k][j].first + i]);
          peak = std::max(peak, Median(&column));
        }
        band_level[g] = peak;
      }
      std::vector<float> outer;
      for (const Profile& pr : profiles[k]) {
        const float* f = &ws->samples[pr.first];
        outer.push_back(band_level[1] - (f[0] + f[1] + f[2]) / 3.0f);
      }
      const float side_contrast = Median(&outer);
      const float min_contrast =
          static_cast<float>(std::max(options.min_edge_contrast, options.edge_contrast_ratio * std::abs(side_contrast)));
      for (size_t j = 0; j < np; ++j) {
        const Profile& pr = profiles[k][j];
        const float* f = &ws->samples[pr.first];
        double t_edge = 0, blur = 0;
        auto at = [&](double t) { return sign * ws->projected.Bilinear(pr.p.x() + t * pr.nd.x(), pr.p.y() + t * pr.nd.y()); };
        const float hi = band_level[std::min<size_t>(kSegments - 1, j * kSegments / np)];
        if (!CrossingToLevel(f, radius, hi, min_contrast, at, &t_edge, &blur)) continue;
        ws->blur.push_back(static_cast<float>(blur));
        // Back to undistorted pixels through the lens's local linearisation.
        ws->points.push_back(pr.q + (t_edge / pr.stretch) * outward);
        ws->along.push_back(pr.s);
      }
      if (!finish_side(k, length)) return false;
    }

    // 3. A side without a band: where the two bars beside it end, measured along each bar at 30,
    // 50 and 70 % of its width (the door's bottom corners are where its side bars meet the floor).
    for (int k = 0; k < 4; ++k) {
      if (!open[k]) continue;
      ws->points.clear(), ws->along.clear(), ws->blur.clear();
      const int before = (k + 3) % 4, after = (k + 1) % 4;
      const double length = (ideal[after] - ideal[k]).norm();
      int ends_found[2] = {0, 0};
      for (int end = 0; end < 2; ++end) {
        // The bar: side `before` ends at corner k; side `after` starts at corner k + 1.
        const int bar = end == 0 ? before : after;
        const Eigen::Vector2d corner = end == 0 ? ideal[k] : ideal[after];
        const Eigen::Vector2d other = end == 0 ? ideal[before] : ideal[(k + 2) % 4];
        const Eigen::Vector2d e = (corner - other).normalized();  // along the bar, towards its end
        const Eigen::Vector2d side_dir = end == 0 ? e : Eigen::Vector2d(-e);
        const Eigen::Vector2d inward(-side_dir.y(), side_dir.x());  // into the frame from the bar's outer edge
        // The corner on the bar's outer line, and the bar's width from the blob.
        const Line& L = lines[bar];
        const Eigen::Vector2d c0 = corner - (L.n.dot(corner) - L.c) * L.n;
        std::vector<float> widths;
        for (const double back : {6.0, 9.0, 12.0}) {
          const Eigen::Vector2d base = c0 - back * px_scale * e;
          // The blob's run inwards from the outer line (its coarse edge may start a bin either side).
          double w = 0;
          bool entered = false;
          for (double x = -2.0 * blob.scale; x < 40.0 * px_scale; x += 0.5) {
            const Eigen::Vector2d pr = camera.DistortPixel(base + x * inward);
            const bool in = blob.Has(pr.x(), pr.y());
            if (in) entered = true, w = x;
            if (entered && !in) break;
          }
          widths.push_back(static_cast<float>(w));
        }
        const double w = Median(&widths);
        if (w < 1.5) continue;
        const float min_contrast = static_cast<float>(std::max(options.min_edge_contrast, 0.1 * frame_contrast));
        for (const double fw : {0.3, 0.5, 0.7}) {
          const Eigen::Vector2d q = c0 + fw * w * inward;
          const Eigen::Vector2d p = camera.DistortPixel(q);
          const Eigen::Vector2d step = camera.DistortPixel(q + e) - p;
          const double stretch = step.norm();
          if (!(stretch > 0.0)) continue;
          const Eigen::Vector2d nd = step / stretch;
          // Two colours only (the bar and what is beyond its end): their own difference is the
          // best projection.
          std::array<Eigen::Vector3f, 64> c;
          if (len > 64) continue;
          for (int i = 0; i < len; ++i) c[i] = LinearAt(rgb, lut, p + (radius - i) * nd);
          const Eigen::Vector3f c_out = (c[0] + c[1] + c[2]) / 3.0f, c_in = (c[len - 1] + c[len - 2] + c[len - 3]) / 3.0f;
          const Eigen::Vector3f diff = c_in - c_out;
          if (diff.norm() < 1e-6f) continue;
          const Eigen::Vector3f u = diff.normalized();
          float f[64];
          for (int i = 0; i < len; ++i) f[i] = u.dot(c[i]);
          auto at = [&](double t) { return u.dot(LinearAt(rgb, lut, p + t * nd)); };
          double t_edge = 0, blur = 0;
          if (!CrossingOnProfile(f, radius, min_contrast, at, &t_edge, &blur)) continue;
          const Eigen::Vector2d point = q + (t_edge / stretch) * e;
          ws->points.push_back(point);
          ws->along.push_back((point - ideal[k]).dot((ideal[after] - ideal[k]) / length));
          ws->blur.push_back(static_cast<float>(blur));
          ++ends_found[end];
        }
      }
      if (ends_found[0] < 2 || ends_found[1] < 2) return Fail(out, "a bar's end on the side without a band was not found");
      if (!finish_side(k, length)) return false;
    }
    std::array<Eigen::Vector2d, 4> next;
    for (int k = 0; k < 4; ++k) {
      if (!Intersect(lines[(k + 3) % 4], lines[k], &next[k])) return Fail(out, "two sides are nearly parallel");
    }
    ideal = next;
  }

  double support = 0.0;
  for (int k = 0; k < 4; ++k) support += open[k] ? 0.25 : 0.25 * std::min(1.0, static_cast<double>(lines[k].count) / count_n[k]);
  Quad refined;
  double ss = 0.0, blur_sum = 0.0;
  int count = 0;
  const double support_reach = options.corner_support_px * px_scale;
  // A side along the image border is the border's, not the frame's: the corners at its ends are
  // not measured. Its coarse ends lie within the margin and one coarse pixel of the border.
  std::array<bool, 4> cut{};
  const double reach = options.border_margin_px * px_scale + 2.0 * blob.scale;
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector2d a = camera.DistortPixel(Eigen::Vector2d(coarse_ideal[k].x, coarse_ideal[k].y));
    const Eigen::Vector2d b = camera.DistortPixel(Eigen::Vector2d(coarse_ideal[(k + 1) % 4].x, coarse_ideal[(k + 1) % 4].y));
    const double w = camera.width - 1.0, h = camera.height - 1.0;
    cut[k] = (a.x() < reach && b.x() < reach) || (a.x() > w - reach && b.x() > w - reach) ||
             (a.y() < reach && b.y() < reach) || (a.y() > h - reach && b.y() > h - reach);
    out->open_side[k] = open[k];
  }
  for (int k = 0; k < 4; ++k) {
    out->undistorted[k] = ideal[k];
    out->raw[k] = camera.DistortPixel(ideal[k]);
    refined[k] = cv::Point2d(ideal[k].x(), ideal[k].y());
    if (!out->raw[k].allFinite()) return Fail(out, "a corner is not finite");
    if ((ideal[k] - Eigen::Vector2d(coarse_ideal[k].x, coarse_ideal[k].y)).norm() > max_shift_px) {
      return Fail(out, "a corner moved too far from the coarse one");
    }
    // Corner k joins side k-1 (ending at it) and side k (starting at it): both need edge points near it.
    out->valid[k] = near_end[(k + 3) % 4] <= support_reach && near_start[k] <= support_reach &&
                    !cut[(k + 3) % 4] && !cut[k] && camera.InImage(out->raw[k], options.border_margin_px);
    const double blur = 0.5 * (side_blur[(k + 3) % 4] + side_blur[k]);
    const double fit = CornerSigma(lines[(k + 3) % 4], lines[k], ideal[k]);
    const double floor = options.corner_sigma_floor_px + options.corner_sigma_blur_ratio * blur;
    const double sigma_ideal = std::sqrt(fit * fit + floor * floor);
    // In raw pixels: through the local Jacobian of the distortion.
    const Eigen::Vector2d du = camera.DistortPixel(ideal[k] + Eigen::Vector2d(1e-3, 0.0)) - out->raw[k];
    const Eigen::Vector2d dv = camera.DistortPixel(ideal[k] + Eigen::Vector2d(0.0, 1e-3)) - out->raw[k];
    const double jac = std::sqrt(std::abs(du.x() * dv.y() - du.y() * dv.x())) / 1e-3;
    out->sigma_px[k] = sigma_ideal * jac;
    ss += lines[k].rms * lines[k].rms * lines[k].count;
    count += lines[k].count;
    blur_sum += side_blur[k];
  }
  if (!IsConvex(refined) || QuadArea(refined) <= 0.0) return Fail(out, "the refined quadrilateral is not convex");
  out->support = support;
  out->residual_px = std::sqrt(ss / std::max(1, count));
  out->blur_px = blur_sum / 4.0;
  return true;
}

}  // namespace imav::detector
