#include "imav_detector/debug_drawing.h"

#include <opencv2/imgproc.hpp>
#include <string>

namespace imav::detector {

void DrawDetections(const std::vector<FrameDetection>& detections, cv::Mat* rgb) {
  constexpr int kShift = 4;  // subpixel drawing: coordinates in 1/16 pixel
  auto fixed = [](const Eigen::Vector2d& p) {
    return cv::Point(cvRound(p.x() * (1 << kShift)), cvRound(p.y() * (1 << kShift)));
  };
  for (const FrameDetection& d : detections) {
    const cv::Scalar colour = d.id == kDoorId ? cv::Scalar(0, 255, 0) : cv::Scalar(255, 255, 0);
    for (int k = 0; k < 4; ++k) {
      if (d.corner_valid[k] && d.corner_valid[(k + 1) % 4]) {
        cv::line(*rgb, fixed(d.corners_raw[k]), fixed(d.corners_raw[(k + 1) % 4]), colour, 1, cv::LINE_AA, kShift);
      }
      if (!d.corner_valid[k]) continue;
      cv::circle(*rgb, fixed(d.corners_raw[k]), 4 << kShift, colour, 1, cv::LINE_AA, kShift);
      cv::putText(*rgb, std::to_string(k), cv::Point(cvRound(d.corners_raw[k].x()) + 5, cvRound(d.corners_raw[k].y()) - 5),
                  cv::FONT_HERSHEY_PLAIN, 0.9, colour, 1, cv::LINE_AA);
    }
    cv::putText(*rgb, d.id + " " + std::to_string(d.score).substr(0, 4),
                cv::Point(cvRound(d.corners_raw[0].x()), cvRound(d.corners_raw[0].y()) - 14), cv::FONT_HERSHEY_PLAIN,
                0.9, colour, 1, cv::LINE_AA);
  }
}

}  // namespace imav::detector
