#include "imav_imagery/h264_round_trip.h"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>
#include <vector>

#include "imav_codec/h264.h"

namespace imav::imagery {

cv::Mat H264StillRoundTrip(const cv::Mat& rgb, uint64_t seed, int bitrate_kbps) {
  CV_Assert(rgb.type() == CV_8UC3 && rgb.isContinuous());
  std::mt19937_64 rng(seed ^ 0x6832363400000000ull);
  const double angle = std::uniform_real_distribution<double>(0.0, 2.0 * M_PI)(rng);
  const double step = std::uniform_real_distribution<double>(1.0, 3.0)(rng);
  std::vector<cv::Mat> clip;
  for (int k = kLeadFrames; k >= 1; --k) {
    const int dx = static_cast<int>(std::lround(k * step * std::cos(angle)));
    const int dy = static_cast<int>(std::lround(k * step * std::sin(angle)));
    const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, dx, 0, 1, dy);
    cv::Mat moved;
    cv::warpAffine(rgb, moved, shift, rgb.size(), cv::INTER_NEAREST, cv::BORDER_REPLICATE);
    clip.push_back(moved);
  }
  clip.push_back(rgb);
  codec::H264Options options;
  options.width = rgb.cols, options.height = rgb.rows, options.bitrate_kbps = bitrate_kbps;
  std::vector<codec::RgbView> views;
  for (const cv::Mat& m : clip) views.push_back({m.data, m.cols, m.rows, m.step[0]});
  const codec::ThroughCodecResult r = codec::ThroughCodec(options, views);
  const codec::DecodedFrame& last = r.frames.back();
  if (last.status != codec::FrameStatus::kOk) throw codec::CodecError("H.264 round trip: " + last.error);
  return cv::Mat(last.image.height, last.image.width, CV_8UC3, const_cast<uint8_t*>(last.image.data.data())).clone();
}

H264RoundTrip MakeH264RoundTrip(int bitrate_kbps) {
  return [bitrate_kbps](const cv::Mat& rgb, uint64_t seed) { return H264StillRoundTrip(rgb, seed, bitrate_kbps); };
}

}  // namespace imav::imagery
