// The debug image: the frames' outlines and corners drawn on the image (rgb8, in place).
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "imav_detector/frame_detection.h"

namespace imav::detector {

// Outline in the frame's complementary colour (green for the door, yellow for the window), each
// corner circled with its index 0-3 (TL TR BR BL) beside it.
void DrawDetections(const std::vector<FrameDetection>& detections, cv::Mat* rgb);

}  // namespace imav::detector
