// The whole detection (colour filter, frame structure, subpixel refinement) on 640x360 rgb8 frames the
// simulator's renderer draws in setup: the door and window from 3 to 14 m, straight and turned,
// default lighting with sensor noise. Run on one core, e.g.
//   taskset -c 0 imav_detector_benchmark --benchmark_min_time=2 --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include <memory>

#include "imav_detector/landmark_detector.h"
#include "rendered_scenes.h"

namespace {

using imav::detector::test::SceneRenderer;
using imav::detector::test::ViewPose;

struct Frames {
  std::unique_ptr<SceneRenderer> scenes;
  std::vector<std::vector<uint8_t>> pixels;
};

Frames& RenderedFrames() {
  static Frames frames = [] {
    Frames f;
    f.scenes = std::make_unique<SceneRenderer>();
    const ViewPose poses[] = {{3.5, 0.25, 1.5, 0.0, 0.0},  {6.0, -1.0, 1.2, 8.0, 3.0}, {9.0, 1.5, 1.8, -10.0, -2.0},
                              {12.0, 0.0, 1.5, 5.0, 0.0}, {14.0, -2.0, 1.0, 12.0, 4.0}};
    imav::sim::RenderSettings settings;
    for (const ViewPose& p : poses) f.pixels.push_back(f.scenes->Render(p, settings, 1));
    return f;
  }();
  return frames;
}

void BM_DetectFrame(benchmark::State& state) {
  Frames& frames = RenderedFrames();
  imav::detector::LandmarkDetector detector(imav::detector::test::SimulatorOptions(), frames.scenes->camera());
  const int w = frames.scenes->camera().width, h = frames.scenes->camera().height;
  std::vector<cv::Mat> images;
  for (auto& p : frames.pixels) images.emplace_back(h, w, CV_8UC3, p.data());
  std::vector<imav::detector::FrameDetection> out;
  std::string error;
  size_t i = 0, found = 0;
  for (auto _ : state) {
    detector.Detect(images[i++ % images.size()], &out, &error);
    found += out.size();
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["landmarks_per_frame"] = static_cast<double>(found) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_DetectFrame)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
