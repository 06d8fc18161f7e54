// Time per solve of every method (SolvePnp end to end: checks, undistortion, solver, cheirality,
// covariance), on the arena façade (n = 4: window, n = 8: door and window; AR.Drone front camera
// with its distortion; sigma 1 px; 10 m) and on Li's planar protocol (sigma 3 px).
// Run: imav_pnp_benchmark --benchmark_min_time=0.5 (one core; report medians with
// --benchmark_repetitions=5 --benchmark_report_aggregates_only=true).
#include <benchmark/benchmark.h>

#include <memory>

#include "imav_common/config_paths.h"
#include "imav_pnp/pnp.h"
#include "imav_pnp/synthetic.h"

namespace imav::pnp {
namespace {

std::vector<SyntheticCase> FacadeCases(int n) {
  static const Arena arena = LoadArena(DefaultArenaPath());
  static const CameraModel camera = LoadCameraInfoYaml(DefaultCameraInfoPath());
  std::mt19937_64 rng(100 + n);
  std::vector<SyntheticCase> cases;
  for (int k = 0; k < 64; ++k) cases.push_back(FacadeCase(arena, camera, n, 10.0, 1.0, rng));
  return cases;
}

std::vector<SyntheticCase> LiCases(int n) {
  std::mt19937_64 rng(200 + n);
  std::vector<SyntheticCase> cases;
  for (int k = 0; k < 64; ++k) cases.push_back(LiPlanarCase(n, 3.0, rng));
  return cases;
}

void Solve(benchmark::State& state, Method method, const std::vector<SyntheticCase>& cases) {
  PnpOptions options;
  options.max_reproj_rms_px = 1e9;  // time every case through to the end
  size_t k = 0;
  int ok = 0;
  for (auto _ : state) {
    const PnpResult r = SolvePnp(method, cases[k++ % cases.size()].problem, options);
    ok += r.ok;
    benchmark::DoNotOptimize(r.R);
  }
  state.counters["ok_fraction"] = benchmark::Counter(ok, benchmark::Counter::kAvgIterations);
}

}  // namespace
}  // namespace imav::pnp

int main(int argc, char** argv) {
  using namespace imav::pnp;
  for (int n : {4, 8}) {
    const auto facade = std::make_shared<std::vector<SyntheticCase>>(FacadeCases(n));
    const auto li = std::make_shared<std::vector<SyntheticCase>>(LiCases(n));
    for (Method m : AllMethods()) {
      benchmark::RegisterBenchmark(("facade/" + MethodName(m) + "/n=" + std::to_string(n)).c_str(),
                                   [m, facade](benchmark::State& s) { Solve(s, m, *facade); })
          ->Unit(benchmark::kMicrosecond);
      benchmark::RegisterBenchmark(("li_planar/" + MethodName(m) + "/n=" + std::to_string(n)).c_str(),
                                   [m, li](benchmark::State& s) { Solve(s, m, *li); })
          ->Unit(benchmark::kMicrosecond);
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
