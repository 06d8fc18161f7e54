#include "imav_detector/detection_json.h"

#include <nlohmann/json.hpp>

namespace imav::detector {

std::string DetectionsJson(const std::string& image, double time_ms, const std::vector<FrameDetection>& detections) {
  nlohmann::json landmarks = nlohmann::json::array();
  for (const FrameDetection& d : detections) {
    nlohmann::json corners = nlohmann::json::array();
    for (const auto& c : d.corners_raw) corners.push_back({c.x(), c.y()});
    landmarks.push_back({{"id", d.id}, {"corners", corners}, {"score", d.score}});
  }
  const nlohmann::json line = {{"image", image}, {"ok", true}, {"time_ms", time_ms}, {"landmarks", landmarks}};
  // Replace, not throw, on invalid UTF-8 in a file name.
  return line.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string ErrorJson(const std::string& image, const std::string& error) {
  const nlohmann::json line = {{"image", image}, {"ok", false}, {"error", error}};
  return line.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace imav::detector
