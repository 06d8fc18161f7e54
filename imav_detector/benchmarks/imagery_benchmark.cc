// The whole detection on imav_imagery's independent pictures (full views, seeds 1-12, every
// condition of the generator) at the drone's two live sizes: 640x360 and 1280x720, each with its
// own camera_info (the same lens, K scaled). Run on one core, e.g.
//   taskset -c 0 imav_detector_imagery_benchmark --benchmark_repetitions=5 --benchmark_report_aggregates_only
#include <benchmark/benchmark.h>

#include <map>
#include <memory>

#include "imagery_eval.h"
#include "imav_detector/landmark_detector.h"
#include "imav_imagery/generator.h"

namespace {

using namespace imav::imagery;

struct Set {
  CameraSpec camera;
  std::vector<cv::Mat> images;
};

const Set& Images(int width) {
  static std::map<int, Set> sets;
  auto it = sets.find(width);
  if (it != sets.end()) return it->second;
  const std::string dir = IMAV_IMAGERY_CONFIG_DIR;
  Set s;
  s.camera = ReadCameraYaml(dir + "/ardrone_front.yaml");
  if (width != s.camera.width) s.camera = ScaleCamera(s.camera, width, width * 9 / 16);
  const Generator generator(ReadArenaYaml(dir + "/arena.yaml"), s.camera);
  for (uint64_t seed = 1; seed <= 12; ++seed) s.images.push_back(generator.Generate(ViewKind::kFull, seed).rgb);
  return sets.emplace(width, std::move(s)).first->second;
}

void BM_DetectImagery(benchmark::State& state) {
  const Set& set = Images(static_cast<int>(state.range(0)));
  imav::detector::LandmarkDetector detector(imav::detector::DetectorOptions(), imav::detector::test::DetectorCamera(set.camera));
  std::vector<imav::detector::FrameDetection> out;
  std::string error;
  size_t i = 0, found = 0;
  for (auto _ : state) {
    detector.Detect(set.images[i++ % set.images.size()], &out, &error);
    found += out.size();
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["landmarks_per_frame"] = static_cast<double>(found) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_DetectImagery)->Arg(640)->Arg(1280)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
