#include "imav_detector/opponent_colour.h"

#include <algorithm>
#include <cmath>

namespace imav::detector {
namespace {

constexpr float kInvSqrt2 = 0.70710678f;

inline float OpponentOfPixel(const uint8_t* p, Colour colour) {
  return (static_cast<float>(colour == kRed ? p[0] : p[2]) - static_cast<float>(p[1])) * kInvSqrt2;
}

}  // namespace

void ComputeCoarseMaps(const cv::Mat& rgb, const DetectorOptions& options, CoarseMaps* maps) {
  const int s = options.coarse_scale;
  const int cw = rgb.cols / s, ch = rgb.rows / s;
  for (int c = 0; c < 2; ++c) {
    maps->opponent[c].create(ch, cw, CV_8UC1);
    maps->mask[c].create(ch, cw, CV_8UC1);
  }
  // Sums over an s x s bin, compared in sum units (no division per pixel).
  const float n = static_cast<float>(s * s);
  const float min_op = static_cast<float>(options.min_opponent) * n;
  const float ratio = static_cast<float>(options.min_opponent_ratio);
  const float margin = static_cast<float>(options.min_other_margin_ratio);
  const float inv_n = 1.0f / n;
  for (int y = 0; y < ch; ++y) {
    uint8_t* o_red = maps->opponent[kRed].ptr<uint8_t>(y);
    uint8_t* o_blue = maps->opponent[kBlue].ptr<uint8_t>(y);
    uint8_t* m_red = maps->mask[kRed].ptr<uint8_t>(y);
    uint8_t* m_blue = maps->mask[kBlue].ptr<uint8_t>(y);
    const uint8_t* rows[4];
    for (int k = 0; k < s; ++k) rows[k] = rgb.ptr<uint8_t>(y * s + k);
    for (int x = 0; x < cw; ++x) {
      int r = 0, g = 0, b = 0;
      for (int k = 0; k < s; ++k) {
        const uint8_t* p = rows[k] + 3 * s * x;
        for (int j = 0; j < s; ++j) {
          r += p[3 * j];
          g += p[3 * j + 1];
          b += p[3 * j + 2];
        }
      }
      const float fr = static_cast<float>(r), fg = static_cast<float>(g), fb = static_cast<float>(b);
      const float mx = std::max(fr, std::max(fg, fb));
      const float o1 = (fr - fg) * kInvSqrt2;  // eq. 1, summed over the bin
      const float o2 = (fb - fg) * kInvSqrt2;  // eq. 2
      o_red[x] = cv::saturate_cast<uint8_t>(o1 * inv_n);
      o_blue[x] = cv::saturate_cast<uint8_t>(o2 * inv_n);
      m_red[x] = (o1 >= min_op && o1 >= ratio * mx && fr - fb >= margin * mx) ? 255 : 0;
      m_blue[x] = (o2 >= min_op && o2 >= ratio * mx && fb - fr >= margin * mx) ? 255 : 0;
    }
  }
}

double OpponentAt(const cv::Mat& rgb, Colour colour, double u, double v) {
  const double x = std::clamp(u, 0.0, static_cast<double>(rgb.cols - 1));
  const double y = std::clamp(v, 0.0, static_cast<double>(rgb.rows - 1));
  const int x0 = std::max(0, std::min(static_cast<int>(x), rgb.cols - 2));
  const int y0 = std::max(0, std::min(static_cast<int>(y), rgb.rows - 2));
  const int x1 = std::min(x0 + 1, rgb.cols - 1), y1 = std::min(y0 + 1, rgb.rows - 1);
  const float ax = static_cast<float>(x - x0), ay = static_cast<float>(y - y0);
  const uint8_t* r0 = rgb.ptr<uint8_t>(y0);
  const uint8_t* r1 = rgb.ptr<uint8_t>(y1);
  const float top = (1.0f - ax) * OpponentOfPixel(r0 + 3 * x0, colour) + ax * OpponentOfPixel(r0 + 3 * x1, colour);
  const float bottom = (1.0f - ax) * OpponentOfPixel(r1 + 3 * x0, colour) + ax * OpponentOfPixel(r1 + 3 * x1, colour);
  return (1.0f - ay) * top + ay * bottom;
}

}  // namespace imav::detector
