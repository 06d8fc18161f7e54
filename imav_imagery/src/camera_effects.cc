#include "imav_imagery/camera_effects.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <vector>

namespace imav::imagery {
namespace {

// A centred, symmetric kernel for a uniform smear of `length` px along `angle_deg`: 256 points
// along the segment, splatted bilinearly (so a smear of 2.3 px is 2.3 px, not 2 or 3).
cv::Mat SmearKernel(double length, double angle_deg) {
  const int half = static_cast<int>(std::ceil(0.5 * length)) + 1;
  cv::Mat k = cv::Mat::zeros(2 * half + 1, 2 * half + 1, CV_32F);
  const double a = angle_deg * M_PI / 180.0;
  constexpr int n = 256;
  for (int i = 0; i < n; ++i) {
    const double f = (i + 0.5) / n - 0.5;
    const double x = half + f * length * std::cos(a), y = half + f * length * std::sin(a);
    const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
    const float ax = static_cast<float>(x - x0), ay = static_cast<float>(y - y0);
    k.at<float>(y0, x0) += (1 - ax) * (1 - ay);
    k.at<float>(y0, x0 + 1) += ax * (1 - ay);
    k.at<float>(y0 + 1, x0) += (1 - ax) * ay;
    k.at<float>(y0 + 1, x0 + 1) += ax * ay;
  }
  return k / cv::sum(k)[0];
}

}  // namespace

std::string CompressionName(CameraEffects::Compression c) {
  switch (c) {
    case CameraEffects::Compression::kNone: return "none";
    case CameraEffects::Compression::kJpeg: return "jpeg";
    case CameraEffects::Compression::kH264: return "h264";
  }
  return "?";
}

cv::Mat ApplyCameraEffects(const cv::Mat& radiance, const CameraEffects& e, const CameraSpec& camera, uint64_t seed) {
  if (radiance.type() != CV_32FC3) throw std::invalid_argument("ApplyCameraEffects: CV_32FC3 radiance expected");
  cv::Mat img = radiance.clone();
  // Optics, in linear light.
  if (e.optical_blur_sigma_px > 0.05) {
    cv::GaussianBlur(img, img, cv::Size(0, 0), e.optical_blur_sigma_px, e.optical_blur_sigma_px, cv::BORDER_REFLECT);
  }
  if (e.motion_blur_px > 0.05) {
    cv::filter2D(img, img, -1, SmearKernel(e.motion_blur_px, e.motion_blur_angle_deg), cv::Point(-1, -1), 0.0,
                 cv::BORDER_REFLECT);
  }
  const double r_max = std::hypot(std::max(camera.cx + 0.5, camera.width - 0.5 - camera.cx),
                                  std::max(camera.cy + 0.5, camera.height - 0.5 - camera.cy));
  const float gain[3] = {static_cast<float>(e.exposure * e.wb_red), static_cast<float>(e.exposure),
                         static_cast<float>(e.exposure * e.wb_blue)};
  // Exposure, white balance, vignetting and the tone curve, to 0-255 (float, not yet quantised).
  cv::Mat tone(img.size(), CV_32FC3);
  const float inv_gamma = static_cast<float>(1.0 / e.gamma);
  for (int v = 0; v < img.rows; ++v) {
    const cv::Vec3f* src = img.ptr<cv::Vec3f>(v);
    cv::Vec3f* dst = tone.ptr<cv::Vec3f>(v);
    for (int u = 0; u < img.cols; ++u) {
      const double r = std::hypot(u - camera.cx, v - camera.cy) / r_max;
      const float vig = static_cast<float>(1.0 - e.vignetting * r * r);
      for (int c = 0; c < 3; ++c) {
        const float x = std::clamp(src[u][c] * gain[c] * vig, 0.0f, 1.0f);
        dst[u][c] = 255.0f * std::pow(x, inv_gamma);
      }
    }
  }
  cv::RNG rng(seed * 0x9E3779B97F4A7C15ULL + 12345);
  cv::Mat out(img.size(), CV_8UC3);
  if (e.bayer) {
    // RGGB photosites: R at (even row, even column), B at (odd, odd); OpenCV calls it BayerBG.
    cv::Mat mosaic(img.size(), CV_8UC1);
    for (int v = 0; v < img.rows; ++v) {
      const cv::Vec3f* src = tone.ptr<cv::Vec3f>(v);
      uint8_t* dst = mosaic.ptr<uint8_t>(v);
      for (int u = 0; u < img.cols; ++u) {
        const int c = (v % 2 == 0) ? (u % 2 == 0 ? 0 : 1) : (u % 2 == 0 ? 1 : 2);
        const double x = src[u][c] + (e.noise_sigma > 0 ? rng.gaussian(e.noise_sigma) : 0.0);
        dst[u] = static_cast<uint8_t>(std::clamp(std::lround(x), 0L, 255L));
      }
    }
    cv::demosaicing(mosaic, out, cv::COLOR_BayerBG2RGB);
  } else {
    for (int v = 0; v < img.rows; ++v) {
      const cv::Vec3f* src = tone.ptr<cv::Vec3f>(v);
      cv::Vec3b* dst = out.ptr<cv::Vec3b>(v);
      for (int u = 0; u < img.cols; ++u) {
        for (int c = 0; c < 3; ++c) {
          const double x = src[u][c] + (e.noise_sigma > 0 ? rng.gaussian(e.noise_sigma) : 0.0);
          dst[u][c] = static_cast<uint8_t>(std::clamp(std::lround(x), 0L, 255L));
        }
      }
    }
  }
  return out;
}

cv::Mat JpegRoundTrip(const cv::Mat& rgb, int quality) {
  cv::Mat bgr, back, out;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  std::vector<uint8_t> buf;
  if (!cv::imencode(".jpg", bgr, buf, {cv::IMWRITE_JPEG_QUALITY, quality})) throw std::runtime_error("JPEG encoding failed");
  back = cv::imdecode(buf, cv::IMREAD_COLOR);
  if (back.empty()) throw std::runtime_error("JPEG decoding failed");
  cv::cvtColor(back, out, cv::COLOR_BGR2RGB);
  return out;
}

}  // namespace imav::imagery
