// The named image sets of the imagery test and report: a generator view kind with its overrides
// and camera size, and the seeds the CI test runs.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "imagery_eval.h"
#include "imav_imagery/h264_round_trip.h"

namespace imav::detector::test {

struct SetSpec {
  std::string name;  // full, partial, negative, jpeg40, h264, full720
  uint64_t first = 1, last = 1;
};

bool ParseSet(const std::string& text, SetSpec* out);  // "NAME:A-B"
// The CI test's sets (their seeds fixed: the regression).
std::vector<SetSpec> CiSets();

// A set's generator and detector (one camera each), ready to grade seeds.
class ImagerySet {
 public:
  explicit ImagerySet(const SetSpec& spec, const DetectorOptions& options = DetectorOptions());
  ImageRecord Run(uint64_t seed, imav::imagery::GeneratedImage* image = nullptr);
  const SetSpec& spec() const { return spec_; }

 private:
  SetSpec spec_;
  imav::imagery::ViewKind kind_ = imav::imagery::ViewKind::kFull;
  imav::imagery::Overrides overrides_;
  std::unique_ptr<imav::imagery::Generator> generator_;
  std::unique_ptr<LandmarkDetector> detector_;
  imav::imagery::H264RoundTrip h264_;  // the h264 set's (imav_codec, 4000 kbit/s)
};

// One row per set: the Markdown table of imagery_eval.h's columns.
std::string SetTable(const std::map<std::string, std::vector<ImageRecord>>& by_set);

}  // namespace imav::detector::test
