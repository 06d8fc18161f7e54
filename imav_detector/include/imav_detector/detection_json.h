// The JSON lines of detect_landmarks (one object per image, no newline inside):
//   {"image": path, "ok": true, "time_ms": t, "landmarks": [{"id": "door"|"window",
//    "corners": [[u,v] x4, TL TR BR BL, raw pixels], "score": s}]}
//   {"image": path, "ok": false, "error": "..."}
#pragma once

#include <string>
#include <vector>

#include "imav_detector/frame_detection.h"

namespace imav::detector {

std::string DetectionsJson(const std::string& image, double time_ms, const std::vector<FrameDetection>& detections);
std::string ErrorJson(const std::string& image, const std::string& error);

}  // namespace imav::detector
