#include "imav_detector/opponent_colour.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace imav::detector {
namespace {

// Hue windows as integer inequalities on one pixel (r, g, b of the binned image):
// red: r is the brightest and |hue| <= H  <=>  60 |g - b| <= H (r - min);
// blue: b is the brightest and hue in [H0, H1], hue = 240 + 60 (r - g) / (b - min)
//   <=>  (H0 - 240)(b - min) <= 60 (r - g) <= (H1 - 240)(b - min).
struct Windows {
  int red_h, blue_lo, blue_hi;  // degrees, rounded
  int min_value;
  int min_span;
};

// Chroma (0-255) of one binned pixel for red and blue, 0 when not of that colour's hue.
inline void Classify(int r, int g, int b, const Windows& w, const int* recip, uint8_t* red, uint8_t* blue) {
  const int mx = std::max(r, std::max(g, b)), mn = std::min(r, std::min(g, b));
  const int span = mx - mn;
  *red = *blue = 0;
  if (mx < w.min_value || span < w.min_span || mx == 0) return;
  const int chroma = (span * recip[mx]) >> 16;  // 255 span / mx
  if (r == mx && 60 * std::abs(g - b) <= w.red_h * span) *red = static_cast<uint8_t>(chroma);
  if (b == mx && b > r && b > g) {
    const int d = 60 * (r - g);
    if (d >= w.blue_lo * span && d <= w.blue_hi * span) *blue = static_cast<uint8_t>(chroma);
  }
}

// Bins the image by `scale` (box mean) and classifies each binned pixel, in one pass.
void BinAndClassify(const cv::Mat& rgb, int scale, const Windows& w, CoarseMaps* maps) {
  static const std::array<int, 256> recip = [] {
    std::array<int, 256> t{};
    for (int i = 1; i < 256; ++i) t[i] = (255 * 65536 + i - 1) / i;
    return t;
  }();
  const cv::Size coarse = maps->chroma[0].size();
  const int n = scale * scale, half = n / 2;
  int shift = -1;  // a power-of-two bin (2 x 2, 4 x 4): a shift, not a division per pixel
  for (int k = 0; k < 8; ++k) {
    if (n == (1 << k)) shift = k;
  }
  for (int y = 0; y < coarse.height; ++y) {
    uint8_t* out = maps->binned.ptr<uint8_t>(y);
    uint8_t* cr = maps->chroma[kRed].ptr<uint8_t>(y);
    uint8_t* cb = maps->chroma[kBlue].ptr<uint8_t>(y);
    for (int x = 0; x < coarse.width; ++x) {
      int sr = 0, sg = 0, sb = 0;
      for (int dy = 0; dy < scale; ++dy) {
        const uint8_t* p = rgb.ptr<uint8_t>(y * scale + dy) + 3 * x * scale;
        for (int dx = 0; dx < scale; ++dx, p += 3) sr += p[0], sg += p[1], sb += p[2];
      }
      int r, g, b;
      if (shift >= 0) {
        r = (sr + half) >> shift, g = (sg + half) >> shift, b = (sb + half) >> shift;
      } else {
        r = (sr + half) / n, g = (sg + half) / n, b = (sb + half) / n;
      }
      out[3 * x] = static_cast<uint8_t>(r), out[3 * x + 1] = static_cast<uint8_t>(g), out[3 * x + 2] = static_cast<uint8_t>(b);
      Classify(r, g, b, w, recip.data(), &cr[x], &cb[x]);
    }
  }
}

}  // namespace

LinearLut::LinearLut(double gamma) {
  for (int i = 0; i < 256; ++i) v[i] = static_cast<float>(std::pow(i / 255.0, gamma));
}

void ComputeCoarseMaps(const cv::Mat& rgb, const DetectorOptions& options, int scale, CoarseMaps* maps) {
  maps->scale = scale;
  const cv::Size coarse(rgb.cols / scale, rgb.rows / scale);
  maps->binned.create(coarse, CV_8UC3);
  for (int c = 0; c < 2; ++c) {
    maps->chroma[c].create(coarse, CV_8UC1);
    maps->grow[c].create(coarse, CV_8UC1);
  }
  const Windows w{static_cast<int>(std::lround(options.red_max_hue_deg)),
                  static_cast<int>(std::lround(options.blue_min_hue_deg - 240.0)),
                  static_cast<int>(std::lround(options.blue_max_hue_deg - 240.0)),
                  static_cast<int>(std::lround(options.min_value)),
                  static_cast<int>(std::lround(options.min_span))};
  BinAndClassify(rgb, scale, w, maps);
  // The grow mask: chroma above the absolute threshold, or, averaged over 3 x 3, above a lower one
  // where it stands out from its surroundings (their mean over a window much wider than a bar): a
  // pale, blurred thin bar on a neutral wall joins its frame, a tinted wall does not. The
  // surroundings are averaged on a grid four times coarser (cheap, and smooth enough).
  const int window = std::max(3, static_cast<int>(std::lround(options.local_window_px * rgb.cols / 640.0 / scale / 4.0)) | 1);
  const int grow = static_cast<int>(std::ceil(options.min_chroma_grow * 255.0));
  const int local = static_cast<int>(std::ceil(options.min_chroma_local * 255.0));
  const int margin = static_cast<int>(std::ceil(options.local_chroma_margin * 255.0));
  const cv::Size quarter(std::max(1, coarse.width / 4), std::max(1, coarse.height / 4));
  for (int c = 0; c < 2; ++c) {
    const cv::Mat& ch = maps->chroma[c];
    cv::resize(ch, maps->small[c], quarter, 0, 0, cv::INTER_AREA);
    cv::blur(maps->small[c], maps->background[c], cv::Size(window, window), cv::Point(-1, -1), cv::BORDER_REPLICATE);
    for (int y = 0; y < coarse.height; ++y) {
      const uint8_t* row = ch.ptr<uint8_t>(y);
      const uint8_t* bg = maps->background[c].ptr<uint8_t>(std::min(y / 4, quarter.height - 1));
      uint8_t* g = maps->grow[c].ptr<uint8_t>(y);
      for (int x = 0; x < coarse.width; ++x) {
        const int v = row[x];
        if (v >= grow) {
          g[x] = 255;
          continue;
        }
        g[x] = 0;
        if (4 * v < 3 * local) continue;  // the pixel itself has at least 3/4 of min_chroma_local
        int sum = 0;
        for (int dy = -1; dy <= 1; ++dy) {
          const uint8_t* r = ch.ptr<uint8_t>(std::clamp(y + dy, 0, coarse.height - 1));
          for (int dx = -1; dx <= 1; ++dx) sum += r[std::clamp(x + dx, 0, coarse.width - 1)];
        }
        const int mean = sum / 9;
        if (mean >= local && mean >= bg[std::min(x / 4, quarter.width - 1)] + margin) g[x] = 255;
      }
    }
  }
}

}  // namespace imav::detector
