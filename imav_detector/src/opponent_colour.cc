#include "imav_detector/opponent_colour.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace imav::detector {
namespace {

constexpr float kInvSqrt2 = 0.70710678f;

inline float OpponentOfPixel(const uint8_t* p, Colour colour) {
  return (static_cast<float>(colour == kRed ? p[0] : p[2]) - static_cast<float>(p[1])) * kInvSqrt2;
}

// Integer thresholds on a binned pixel (the bin's mean, 0-255 per channel):
// O = (c - g)/sqrt(2) >= t  <=>  (c - g) * 256 >= round(t * sqrt(2) * 256); ratios likewise.
struct Thresholds {
  int min_diff;   // ceil(min_opponent * sqrt(2))
  int ratio_q8;   // min_opponent_ratio * sqrt(2) * 256
  int margin_q8;  // min_other_margin_ratio * 256
};

void ThresholdRows(const cv::Mat& binned, const Thresholds& th, CoarseMaps* maps) {
  for (int y = 0; y < binned.rows; ++y) {
    const uint8_t* p = binned.ptr<uint8_t>(y);
    uint8_t* o_red = maps->opponent[kRed].ptr<uint8_t>(y);
    uint8_t* o_blue = maps->opponent[kBlue].ptr<uint8_t>(y);
    uint8_t* m_red = maps->mask[kRed].ptr<uint8_t>(y);
    uint8_t* m_blue = maps->mask[kBlue].ptr<uint8_t>(y);
    for (int x = 0; x < binned.cols; ++x, p += 3) {
      const int r = p[0], g = p[1], b = p[2];
      const int mx = std::max(r, std::max(g, b));
      const int d1 = r - g, d2 = b - g;  // sqrt(2) O1 and sqrt(2) O2 (eq. 1-2)
      o_red[x] = static_cast<uint8_t>(std::clamp((d1 * 181) >> 8, 0, 255));  // 181/256 ~ 1/sqrt(2)
      o_blue[x] = static_cast<uint8_t>(std::clamp((d2 * 181) >> 8, 0, 255));
      m_red[x] = (d1 >= th.min_diff && d1 * 256 >= th.ratio_q8 * mx && (r - b) * 256 >= th.margin_q8 * mx) ? 255 : 0;
      m_blue[x] = (d2 >= th.min_diff && d2 * 256 >= th.ratio_q8 * mx && (b - r) * 256 >= th.margin_q8 * mx) ? 255 : 0;
    }
  }
}

}  // namespace

void ComputeCoarseMaps(const cv::Mat& rgb, const DetectorOptions& options, CoarseMaps* maps) {
  const int s = options.coarse_scale;
  const cv::Size coarse(rgb.cols / s, rgb.rows / s);
  for (int c = 0; c < 2; ++c) {
    maps->opponent[c].create(coarse, CV_8UC1);
    maps->mask[c].create(coarse, CV_8UC1);
  }
  if (s > 1) {
    // Box binning (OpenCV's vectorised area resize), exact for integer factors.
    cv::resize(rgb(cv::Rect(0, 0, coarse.width * s, coarse.height * s)), maps->binned, coarse, 0.0, 0.0,
               cv::INTER_AREA);
  }
  constexpr double kSqrt2 = 1.41421356237;
  const Thresholds th{static_cast<int>(std::ceil(options.min_opponent * kSqrt2)),
                      static_cast<int>(std::lround(options.min_opponent_ratio * kSqrt2 * 256.0)),
                      static_cast<int>(std::lround(options.min_other_margin_ratio * 256.0))};
  ThresholdRows(s > 1 ? maps->binned : rgb, th, maps);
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
