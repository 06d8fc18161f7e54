#include "imagery_sets.h"

#include <chrono>
#include <cstdio>
#include <stdexcept>

namespace imav::detector::test {

using namespace imav::imagery;

bool ParseSet(const std::string& text, SetSpec* out) {
  const auto colon = text.find(':');
  if (colon == std::string::npos) return false;
  out->name = text.substr(0, colon);
  unsigned long a = 0, b = 0;
  if (std::sscanf(text.c_str() + colon + 1, "%lu-%lu", &a, &b) != 2 || b < a) return false;
  out->first = a, out->last = b;
  for (const char* n : {"full", "partial", "negative", "jpeg40", "h264", "full720"}) {
    if (out->name == n) return true;
  }
  return false;
}

std::vector<SetSpec> CiSets() {
  return {{"full", 1, 160}, {"partial", 1, 60}, {"negative", 1, 100}, {"jpeg40", 1, 30}, {"h264", 1, 30},
          {"full720", 1, 16}};
}

ImagerySet::ImagerySet(const SetSpec& spec, const DetectorOptions& options) : spec_(spec) {
  const std::string dir = IMAV_IMAGERY_CONFIG_DIR;
  CameraSpec camera = ReadCameraYaml(dir + "/ardrone_front.yaml");
  if (spec.name == "full720") camera = ScaleCamera(camera, 1280, 720);
  if (spec.name == "partial") kind_ = ViewKind::kPartial;
  if (spec.name == "negative") kind_ = ViewKind::kNegative;
  if (spec.name == "jpeg40") overrides_.jpeg_quality = 40;
  if (spec.name == "h264") overrides_.h264 = true, h264_ = MakeH264RoundTrip(4000);
  generator_ = std::make_unique<Generator>(ReadArenaYaml(dir + "/arena.yaml"), camera);
  detector_ = std::make_unique<LandmarkDetector>(options, DetectorCamera(camera));
}

ImageRecord ImagerySet::Run(uint64_t seed, GeneratedImage* image) {
  GeneratedImage local;
  GeneratedImage& img = image ? *image : local;
  img = generator_->Generate(kind_, seed, overrides_, h264_ ? &h264_ : nullptr);
  std::vector<FrameDetection> out;
  std::string error;
  const auto t0 = std::chrono::steady_clock::now();
  if (!detector_->Detect(img.rgb, &out, &error)) throw std::runtime_error("detector refused an image: " + error);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return Grade(img, out, ms);
}

std::string SetTable(const std::map<std::string, std::vector<ImageRecord>>& by_set) {
  Grouping rows;
  std::vector<ImageRecord> all;
  std::map<const ImageRecord*, std::string> names;
  for (const auto& [name, recs] : by_set) all.insert(all.end(), recs.begin(), recs.end());
  // Rows by the set each record came from: records are matched by their position in `all`.
  size_t offset = 0;
  std::vector<std::pair<size_t, size_t>> ranges;
  for (const auto& [name, recs] : by_set) ranges.emplace_back(offset, offset + recs.size()), offset += recs.size();
  size_t i = 0;
  for (const auto& [name, recs] : by_set) {
    const auto range = ranges[i++];
    const ImageRecord* base = all.data();
    rows.emplace_back(name, [range, base](const ImageRecord& r) {
      const size_t idx = static_cast<size_t>(&r - base);
      return idx >= range.first && idx < range.second;
    });
  }
  return MarkdownTable(all, rows);
}

}  // namespace imav::detector::test
