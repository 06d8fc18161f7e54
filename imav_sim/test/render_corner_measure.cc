#include "render_corner_measure.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace imav::sim::test {
namespace {

constexpr int kCornerMargin = 2;  // pixels of an edge left out next to each corner

struct Line {
  Eigen::Vector2d point, direction;
};

Line FitLine(const std::vector<Eigen::Vector2d>& pts, double* rms) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : pts) mean += p;
  mean /= static_cast<double>(pts.size());
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (const auto& p : pts) scatter += (p - mean) * (p - mean).transpose();
  // Principal axis of the 2x2 scatter in closed form; the smaller eigenvalue is the residual.
  const double a = scatter(0, 0), b = scatter(0, 1), c = scatter(1, 1);
  const double angle = 0.5 * std::atan2(2 * b, a - c);
  const double smaller = 0.5 * (a + c) - std::hypot(0.5 * (a - c), b);
  *rms = std::sqrt(std::max(0.0, smaller) / static_cast<double>(pts.size()));
  return {mean, {std::cos(angle), std::sin(angle)}};
}

Eigen::Vector2d Intersect(const Line& a, const Line& b) {
  Eigen::Matrix2d m;
  m << a.direction, -b.direction;
  const Eigen::Vector2d t = m.colPivHouseholderQr().solve(b.point - a.point);
  return a.point + t(0) * a.direction;
}

class Profile {
 public:
  Profile(const Image& image, bool red) : image_(image), red_(red) {}
  double At(int u, int v) const {
    if (u < 0 || v < 0 || u >= image_.width || v >= image_.height) return 0.0;
    return red_ ? image_.O1(u, v) : image_.O2(u, v);
  }

 private:
  const Image& image_;
  bool red_;
};

}  // namespace

bool MeasureFrame(const Image& image, const CameraModel& camera, bool red, MeasuredFrame* out, std::string* why) {
  const int w = image.width, h = image.height;
  const Profile o(image, red);
  double peak = 0.0;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) peak = std::max(peak, o.At(u, v));
  if (peak < 20.0) return *why = "no frame of this colour in the image", false;

  // The largest 4-connected region above half the peak.
  std::vector<int> label(static_cast<size_t>(w) * h, -1);
  int best = -1;
  size_t best_size = 0;
  for (int start = 0, next = 0; start < w * h; ++start) {
    if (label[start] != -1 || o.At(start % w, start / w) <= peak / 2) continue;
    std::vector<int> stack = {start};
    label[start] = next;
    size_t size = 0;
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      ++size;
      const int u = i % w, v = i / w;
      const int nu[4] = {u - 1, u + 1, u, u}, nv[4] = {v, v, v - 1, v + 1};
      for (int k = 0; k < 4; ++k) {
        if (nu[k] < 0 || nv[k] < 0 || nu[k] >= w || nv[k] >= h) continue;
        const int j = nv[k] * w + nu[k];
        if (label[j] == -1 && o.At(nu[k], nv[k]) > peak / 2) label[j] = next, stack.push_back(j);
      }
    }
    if (size > best_size) best = next, best_size = size;
    ++next;
  }
  auto in = [&](int u, int v) { return u >= 0 && v >= 0 && u < w && v < h && label[v * w + u] == best; };

  // The bar's level: median over region pixels whose 3x3 neighbourhood is all region (flat shading
  // makes every bar the same colour), else the peak.
  std::vector<double> interior;
  Eigen::Vector2i tl(w, h), tr(-1, h), br(-1, -1), bl(w, -1);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      if (!in(u, v)) continue;
      bool inner = true;
      for (int dv = -1; dv <= 1; ++dv)
        for (int du = -1; du <= 1; ++du) inner = inner && in(u + du, v + dv);
      if (inner) interior.push_back(o.At(u, v));
      // Coarse corners: the region's extremes along the diagonals.
      if (u + v < tl.x() + tl.y()) tl = {u, v};
      if (u - v > tr.x() - tr.y()) tr = {u, v};
      if (u + v > br.x() + br.y()) br = {u, v};
      if (u - v < bl.x() - bl.y()) bl = {u, v};
    }
  }
  double bar = peak;
  if (!interior.empty()) {
    std::nth_element(interior.begin(), interior.begin() + interior.size() / 2, interior.end());
    bar = interior[interior.size() / 2];
  }

  // Halfway crossing along a scanline: `outward` steps from the edge pixel (the region's last
  // pixel) away from the bar. The background level is the median of three samples 3..5 px out;
  // the bar must reach 95 % of its level within 3 px inside, else the scanline is mixed and left out.
  auto crossing = [&](Eigen::Vector2i edge, Eigen::Vector2i outward, Eigen::Vector2d* point) {
    auto sample = [&](int k) { return o.At(edge.x() + k * outward.x(), edge.y() + k * outward.y()); };
    double bg[3] = {sample(3), sample(4), sample(5)};
    std::sort(bg, bg + 3);
    double inside = 0.0;
    for (int k = 0; k <= 3; ++k) inside = std::max(inside, sample(-k));
    if (inside < 0.95 * bar) return false;
    const double mid = 0.5 * (bar + bg[1]);
    for (int k = 2; k >= -1; --k) {  // from outside inwards: first step from below to above mid
      const double a = sample(k + 1), b = sample(k);
      if (a < mid && b >= mid) {
        const double t = (mid - a) / (b - a);  // fraction of the step from k+1 to k
        const double pos = (k + 1) - t;
        *point = Eigen::Vector2d(edge.x() + pos * outward.x(), edge.y() + pos * outward.y());
        return true;
      }
    }
    return false;
  };

  std::array<std::vector<Eigen::Vector2d>, 4> pts;  // left, top, right, bottom; undistorted px
  auto add = [&](int side, Eigen::Vector2i edge, Eigen::Vector2i outward) {
    Eigen::Vector2d p, ideal;
    if (crossing(edge, outward, &p) && camera.UndistortPixel(p, &ideal)) pts[side].push_back(ideal);
  };
  for (int v = tl.y() + kCornerMargin; v <= bl.y() - kCornerMargin; ++v) {
    for (int u = 0; u < w; ++u)
      if (in(u, v)) { add(0, {u, v}, {-1, 0}); break; }
  }
  for (int v = tr.y() + kCornerMargin; v <= br.y() - kCornerMargin; ++v) {
    for (int u = w - 1; u >= 0; --u)
      if (in(u, v)) { add(2, {u, v}, {1, 0}); break; }
  }
  for (int u = tl.x() + kCornerMargin; u <= tr.x() - kCornerMargin; ++u) {
    for (int v = 0; v < h; ++v)
      if (in(u, v)) { add(1, {u, v}, {0, -1}); break; }
  }
  for (int u = bl.x() + kCornerMargin; u <= br.x() - kCornerMargin; ++u) {
    // Only where the bottom-most region pixel is on the bottom edge (a door's opening has none).
    const double chord = bl.y() + (br.y() - bl.y()) * double(u - bl.x()) / std::max(1, br.x() - bl.x());
    for (int v = h - 1; v >= 0; --v) {
      if (!in(u, v)) continue;
      if (std::abs(v - chord) < 4.0) add(3, {u, v}, {0, 1});
      break;
    }
  }

  std::array<Line, 4> lines;
  for (int side = 0; side < 4; ++side) {
    out->edge_points[side] = static_cast<int>(pts[side].size());
    if (pts[side].size() < 2) {
      *why = "edge " + std::to_string(side) + " (left, top, right, bottom) has " + std::to_string(pts[side].size()) +
             " points";
      return false;
    }
    lines[side] = FitLine(pts[side], &out->edge_rms[side]);
  }
  // Corner order: top-left = left x top, top-right = top x right, ...
  const int pairs[4][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}};
  for (int c = 0; c < 4; ++c) {
    out->corners[c] = camera.DistortPixel(Intersect(lines[pairs[c][0]], lines[pairs[c][1]]));
  }
  return true;
}

}  // namespace imav::sim::test
