// imav_detector_imagery_report: the detector on imav_imagery's pictures, with per-condition tables.
//   imav_detector_imagery_report [--set NAME:A-B]... [--option NAME=VALUE]... [--markdown FILE]
//                                [--corners FILE.csv] [--errors] [--dump DIR]
// Sets: full, partial, negative (the generator's kinds), jpeg40 (full views at JPEG quality 40),
// h264 (full views through H.264 at 4000 kbit/s, imav_codec), full720 (full views at 1280x720).
// Without --set: the CI test's seeds (imagery_detection_test.cc). --dump writes the images that
// had an error, with the detections drawn, and their truth lines. --option sets a DetectorOptions
// field by its config/detector.yaml name (to try values before changing a default). --corners writes
// every graded corner: set, seed, frame, corner, error u and v (px), sigma, distance, compression.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "imagery_eval.h"
#include "imagery_sets.h"
#include "imav_detector/debug_drawing.h"

using namespace imav::detector;
using namespace imav::detector::test;

namespace {

// "name=value" onto the option of that name; false for an unknown name, a bad value or options
// that Validate() refuses.
bool SetOption(const std::string& text, DetectorOptions* options) {
  const auto eq = text.find('=');
  if (eq == std::string::npos) return false;
  const std::string name = text.substr(0, eq), value = text.substr(eq + 1);
  bool found = false, parsed = false;
  VisitOptions(options, [&](const char* n, auto* field) {
    if (name != n) return;
    found = true;
    std::istringstream in(value);
    in >> std::boolalpha >> *field;
    parsed = !in.fail() && in.peek() == EOF;
  });
  return found && parsed && options->Validate().empty();
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<SetSpec> sets;
  DetectorOptions options;
  std::string markdown, dump, corners_csv;
  bool errors = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--set" && i + 1 < argc) {
      SetSpec s;
      if (!ParseSet(argv[++i], &s)) {
        std::cerr << "bad --set " << argv[i] << "\n";
        return 2;
      }
      sets.push_back(s);
    } else if (a == "--option" && i + 1 < argc) {
      if (!SetOption(argv[++i], &options)) {
        std::cerr << "bad --option " << argv[i] << "\n";
        return 2;
      }
    } else if (a == "--corners" && i + 1 < argc) {
      corners_csv = argv[++i];
    } else if (a == "--markdown" && i + 1 < argc) {
      markdown = argv[++i];
    } else if (a == "--dump" && i + 1 < argc) {
      dump = argv[++i];
    } else if (a == "--errors") {
      errors = true;
    } else {
      std::cerr << "usage: imav_detector_imagery_report [--set NAME:A-B]... [--option NAME=VALUE]... [--markdown FILE] "
                   "[--corners FILE.csv] [--errors] [--dump DIR]\n";
      return 2;
    }
  }
  if (sets.empty()) sets = CiSets();
  std::map<std::string, std::vector<ImageRecord>> by_set;
  std::vector<ImageRecord> all;
  for (const SetSpec& s : sets) {
    ImagerySet run(s, options);
    for (uint64_t seed = s.first; seed <= s.last; ++seed) {
      imav::imagery::GeneratedImage img;
      const ImageRecord r = run.Run(seed, &img);
      if (errors) {
        for (const auto& e : r.errors) std::cout << s.name << " " << seed << ": " << e << "\n";
      }
      if (!dump.empty() && !r.errors.empty()) {
        std::filesystem::create_directories(dump);
        cv::Mat rgb = img.rgb.clone(), bgr;
        DrawDetections(r.detections, &rgb);
        cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
        const std::string file = s.name + "_" + std::to_string(seed) + ".png";
        cv::imwrite(dump + "/" + file, bgr);
        cv::cvtColor(img.rgb, bgr, cv::COLOR_RGB2BGR);
        cv::imwrite(dump + "/raw_" + file, bgr);
        std::ofstream(dump + "/truth.jsonl", std::ios::app) << imav::imagery::TruthJson(img, file) << "\n";
      }
      by_set[s.name].push_back(r);
      all.push_back(r);
    }
  }
  if (!corners_csv.empty()) {
    std::ofstream csv(corners_csv);
    csv << "set,seed,frame,corner,ex,ey,sigma,distance_m,fully_visible,identity_ok,compression\n";
    for (const auto& [name, recs] : by_set) {
      for (const ImageRecord& r : recs) {
        for (const CornerRecord& c : r.corners) {
          csv << name << "," << r.conditions.seed << "," << c.frame << "," << c.corner << "," << c.ex << "," << c.ey << ","
              << c.sigma << "," << c.distance_m << "," << c.frame_fully_visible << "," << c.identity_ok << ","
              << imav::imagery::CompressionName(r.conditions.effects.compression) << "\n";
        }
      }
    }
  }
  std::ostringstream md;
  md << "## Sets\n\n" << SetTable(by_set) << "\n## error / sigma by distance (every valid corner of the positive sets)\n\n";
  md << "| distance | corners | RMS error/sigma u | v |\n| --- | --- | --- | --- |\n";
  std::vector<ImageRecord> positives;
  for (const auto& r : all) {
    if (r.conditions.kind != imav::imagery::ViewKind::kNegative) positives.push_back(r);
  }
  for (const RatioBin& b : RatiosByDistance(positives)) {
    char line[160];
    std::snprintf(line, sizeof line, "| %s | %d | %.2f | %.2f |\n", b.label.c_str(), b.n, b.rms_u, b.rms_v);
    md << line;
  }
  md << "\n## By condition (every set together)\n\n";
  for (const auto& [name, rows] : ConditionGroups()) md << "### " << name << "\n\n" << MarkdownTable(all, rows) << "\n";
  std::cout << md.str();
  if (!markdown.empty()) std::ofstream(markdown) << md.str();
  return 0;
}
