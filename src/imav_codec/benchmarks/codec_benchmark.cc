// Encode and decode time per frame of the H.264 link (imav_codec/h264.h) at the drone's two live
// sizes, on the tests' synthetic video, one thread. Each iteration is one frame of a 90-frame
// (three-GOP) loop, so the time is the mean over I and P frames; the colour conversion is inside
// (RGB -> YUV before encoding, YUV -> RGB after decoding), and timed alone as well.
// Run (one core; medians in README.md):
//   taskset -c 0 imav_codec_benchmark --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <map>
#include <memory>

#include "imav_codec/h264.h"
#include "synthetic_video.h"

namespace imav::codec {
namespace {

constexpr int kLoop = 90;

const std::vector<RgbImage>& Frames(int width, int height) {
  static std::map<int, std::vector<RgbImage>> cache;
  auto it = cache.find(width);
  if (it == cache.end()) it = cache.emplace(width, testing::SyntheticVideo(width, height).Frames(kLoop)).first;
  return it->second;
}

const std::vector<Packet>& Packets(int width, int height) {
  static std::map<int, std::vector<Packet>> cache;
  auto it = cache.find(width);
  if (it == cache.end()) {
    H264Options o;
    o.width = width;
    o.height = height;
    H264Encoder encoder(o);
    std::vector<Packet> packets;
    for (const RgbImage& f : Frames(width, height)) packets.push_back(encoder.Encode(f.View()));
    it = cache.emplace(width, std::move(packets)).first;
  }
  return it->second;
}

void Encode(benchmark::State& state) {
  const int w = static_cast<int>(state.range(0)), h = static_cast<int>(state.range(1));
  const std::vector<RgbImage>& frames = Frames(w, h);
  H264Options o;
  o.width = w;
  o.height = h;
  H264Encoder encoder(o);
  std::size_t k = 0, bytes = 0;
  for (auto _ : state) {
    const Packet p = encoder.Encode(frames[k++ % kLoop].View());
    bytes += p.data.size();
    benchmark::DoNotOptimize(p.data.data());
  }
  state.counters["kbit/s"] = benchmark::Counter(bytes * 8.0 * o.fps / 1000.0 / static_cast<double>(k));
}

void Decode(benchmark::State& state) {
  const int w = static_cast<int>(state.range(0)), h = static_cast<int>(state.range(1));
  const std::vector<Packet>& packets = Packets(w, h);
  H264Decoder decoder(w, h);
  std::int64_t k = 0;
  int bad = 0;
  for (auto _ : state) {
    // The loop's packets renumbered to run on: frame 90 is the loop's IDR frame 0 again.
    const Packet& p = packets[k % kLoop];
    const DecodedFrame d = decoder.Decode(p.data.data(), p.data.size(), k++);
    bad += d.status != FrameStatus::kOk;
    benchmark::DoNotOptimize(d.image.data.data());
  }
  state.counters["not_ok"] = bad;
}

void RgbToYuv(benchmark::State& state) {
  const int w = static_cast<int>(state.range(0)), h = static_cast<int>(state.range(1));
  const RgbImage& f = Frames(w, h)[0];
  std::vector<std::uint8_t> y(static_cast<std::size_t>(w) * h), cb(y.size() / 4), cr(y.size() / 4);
  for (auto _ : state) {
    RgbToYuv420(f.View(), y.data(), w, cb.data(), w / 2, cr.data(), w / 2);
    benchmark::DoNotOptimize(y.data());
  }
}

void YuvToRgb(benchmark::State& state) {
  const int w = static_cast<int>(state.range(0)), h = static_cast<int>(state.range(1));
  const RgbImage& f = Frames(w, h)[0];
  std::vector<std::uint8_t> y(static_cast<std::size_t>(w) * h), cb(y.size() / 4), cr(y.size() / 4);
  RgbToYuv420(f.View(), y.data(), w, cb.data(), w / 2, cr.data(), w / 2);
  RgbImage out;
  for (auto _ : state) {
    Yuv420ToRgb(y.data(), w, cb.data(), w / 2, cr.data(), w / 2, w, h, &out);
    benchmark::DoNotOptimize(out.data.data());
  }
}

BENCHMARK(Encode)->Args({640, 360})->Args({1280, 720})->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(Decode)->Args({640, 360})->Args({1280, 720})->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(RgbToYuv)->Args({640, 360})->Args({1280, 720})->Unit(benchmark::kMillisecond);
BENCHMARK(YuvToRgb)->Args({640, 360})->Args({1280, 720})->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace imav::codec

BENCHMARK_MAIN();
