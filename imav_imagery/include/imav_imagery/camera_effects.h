// From the scene's linear radiance to the 8-bit picture a camera delivers: optics (defocus blur,
// motion blur, vignetting) in linear light, exposure and white balance, the tone curve, sensor noise
// (optionally on a Bayer mosaic, then demosaiced), quantisation, and lossy compression.
#pragma once

#include <cstdint>
#include <functional>
#include <opencv2/core.hpp>
#include <string>

#include "imav_imagery/config.h"

namespace imav::imagery {

struct CameraEffects {
  double optical_blur_sigma_px = 0.0;  // Gaussian point spread (defocus, lens softness)
  double motion_blur_px = 0.0;         // length of a uniform straight smear, centred: the truth is mid-exposure
  double motion_blur_angle_deg = 0.0;
  double vignetting = 0.0;  // fall-off at the image corner farthest from the principal point: 1 - v (r / r_max)^2
  double exposure = 1.0;    // linear gain before the tone curve
  double wb_red = 1.0, wb_blue = 1.0;  // white-balance gains (green 1)
  double gamma = 2.2;                  // tone curve: out = in^(1/gamma), clipped at 1
  bool bayer = false;                  // RGGB mosaic, noise per photosite, OpenCV's bilinear demosaic
  double noise_sigma = 0.0;            // Gaussian, grey levels of the 8-bit output
  enum class Compression { kNone, kJpeg, kH264 } compression = Compression::kNone;
  int jpeg_quality = 95;
};

std::string CompressionName(CameraEffects::Compression c);

// CV_32FC3 linear RGB radiance to CV_8UC3 RGB, compression not applied. `seed` drives the noise.
cv::Mat ApplyCameraEffects(const cv::Mat& radiance, const CameraEffects& effects, const CameraSpec& camera, uint64_t seed);

// An RGB image through JPEG at `quality` (libjpeg via OpenCV: 4:2:0 chroma) and back.
cv::Mat JpegRoundTrip(const cv::Mat& rgb, int quality);

// A caller-supplied H.264 round trip (encoder, the lost packets, decoder); the generator links no codec.
using H264RoundTrip = std::function<cv::Mat(const cv::Mat& rgb, uint64_t seed)>;

}  // namespace imav::imagery
