// The detector graded on imav_imagery's independent pictures: every reported corner against the
// generator's truth (cv::projectPoints of the arena's corners), the frames it should have found,
// the identities, the false detections, and error / sigma; grouped by condition. Shared by the
// CI test (imagery_detection_test.cc) and the report tool (imagery_report_main.cc).
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "imav_detector/landmark_detector.h"
#include "imav_imagery/generator.h"

namespace imav::detector::test {

// The detector's camera for a generator's camera (the same numbers, through imav_common's type).
CameraModel DetectorCamera(const imagery::CameraSpec& spec);

struct CornerRecord {
  std::string frame;
  int corner = 0;
  double ex = 0, ey = 0;  // reported - true, raw pixels
  double sigma = 0;       // the reported one-sigma
  double distance_m = 0;  // camera to the frame
  bool frame_fully_visible = false;
  bool identity_ok = true;
};

struct FrameOutcome {
  std::string id;
  bool wanted = false;    // fully visible and at least 30 px tall: recall counts it
  bool found = false;     // reported with four valid corners, all of the right identity
  bool reported = false;  // reported at all (any valid corner)
  int valid_corners = 0, visible_corners = 0;
};

struct ImageRecord {
  imagery::Conditions conditions;
  std::vector<imagery::FrameTruth> truth;
  std::vector<FrameDetection> detections;
  std::vector<CornerRecord> corners;
  std::vector<FrameOutcome> frames;
  int identity_errors = 0;   // a valid corner nearer another true corner (outer or inner, either frame)
  int false_detections = 0;  // a landmark where its frame shows no band at all (every negative's landmark)
  double time_ms = 0;
  std::vector<std::string> errors;  // what went wrong, for the test's messages
};

// Grades one image's detections against its truth.
ImageRecord Grade(const imagery::GeneratedImage& image, const std::vector<FrameDetection>& detections, double time_ms);

// Summary statistics of a set of records.
struct Stats {
  int images = 0, wanted = 0, found = 0, corners = 0, identity_errors = 0, false_detections = 0;
  int negatives = 0, negative_detections = 0;
  int partial_frames = 0, partial_reported = 0, partial_valid_corners = 0, partial_visible_corners = 0;
  double sum_sq = 0;  // of the corner errors (2-D), frames fully visible
  double sum_ratio_u = 0, sum_ratio_v = 0;
  int ratio_n = 0;    // corners with a sigma (every valid corner of a positive image)
  double max_time_ms = 0, sum_time_ms = 0;
  double Recall() const { return wanted ? static_cast<double>(found) / wanted : 1.0; }
  double RmsPx() const { return corners ? std::sqrt(sum_sq / corners) : 0.0; }
  double RatioU() const { return ratio_n ? std::sqrt(sum_ratio_u / ratio_n) : 0.0; }
  double RatioV() const { return ratio_n ? std::sqrt(sum_ratio_v / ratio_n) : 0.0; }
  void Add(const ImageRecord& r);
};

Stats Summarise(const std::vector<ImageRecord>& records, const std::function<bool(const ImageRecord&)>& keep = nullptr);

// Per-condition groups: name -> (bin label -> predicate), and a Markdown table of them.
using Grouping = std::vector<std::pair<std::string, std::function<bool(const ImageRecord&)>>>;
std::map<std::string, Grouping> ConditionGroups();
// Distance bins for error / sigma (of the frame's distance): 1.5-3, 3-5, 5-8, 8-12, 12-16+ m.
std::vector<std::pair<std::string, std::function<bool(double)>>> DistanceBins();
// error / sigma per distance bin, over the valid corners of positive images.
struct RatioBin {
  std::string label;
  int n = 0;
  double rms_u = 0, rms_v = 0;
};
std::vector<RatioBin> RatiosByDistance(const std::vector<ImageRecord>& records);

std::string MarkdownTable(const std::vector<ImageRecord>& records, const Grouping& rows);

}  // namespace imav::detector::test
