// Speed of the filter's kernels on one core: IMU prediction, pose update, and a pose 100 ms late
// (20 IMU samples at 200 Hz re-propagated). The filter state comes from a 2 s synthetic flight.
#include <benchmark/benchmark.h>

#include <cmath>

#include "imav_common/so3.h"
#include "imav_ekf/filter.h"
#include "imav_ekf/propagation.h"
#include "imav_ekf/updates.h"

namespace imav::ekf {
namespace {

// A hovering drone, slightly tilted and turning: IMU at 200 Hz, a pose every 1/30 s.
ImuSample ImuAt(double t) {
  ImuSample s;
  s.t = t;
  s.gyro = Eigen::Vector3d(0.01 * std::sin(t), -0.02, 0.1);
  s.accel = Eigen::Vector3d(0.3 * std::cos(t), -0.2, 9.81);
  return s;
}

PoseMeasurement PoseAt(double t, const Estimate& e) {
  PoseMeasurement m;
  m.t = t;
  m.p = e.x.p + Eigen::Vector3d(0.01, -0.02, 0.01);
  m.q = (e.x.q * ExpQ(Eigen::Vector3d(0.005, 0.002, -0.004))).normalized();
  m.cov = Matrix6d::Identity() * 0.0025;
  return m;
}

Ekf WarmFilter(double* t) {
  Ekf ekf{FilterParams{}};
  *t = 1.0;
  for (int k = 0; k < 400; ++k) {
    *t = 1.0 + 0.005 * k;
    ekf.AddImu(ImuAt(*t));
    if (k % 7 == 6) ekf.AddPose(PoseAt(*t - 0.05, ekf.estimate()));
  }
  return ekf;
}

void BM_ImuPrediction(benchmark::State& state) {
  double t;
  const Estimate e = WarmFilter(&t).estimate();
  NominalState x = e.x;
  ErrorCov P = e.P;
  const ImuNoise noise;
  ImuSample a = ImuAt(t);
  for (auto _ : state) {
    const ImuSample b = ImuAt(a.t + 0.005);
    Propagate(x, P, a, b, noise, 0.005, 9.81);
    a = b;
    benchmark::DoNotOptimize(P.data());
  }
}
BENCHMARK(BM_ImuPrediction);

void BM_PoseUpdate(benchmark::State& state) {
  double t;
  const Estimate e = WarmFilter(&t).estimate();
  const PoseMeasurement m = PoseAt(t, e);
  const PoseInput cfg;
  for (auto _ : state) {
    NominalState x = e.x;  // the same update every time (includes copying x and P, ~0.1 us)
    ErrorCov P = e.P;
    benchmark::DoNotOptimize(UpdatePose(x, P, m, cfg));
    benchmark::DoNotOptimize(P.data());
  }
}
BENCHMARK(BM_PoseUpdate);

// A pose stamped 100 ms before the latest IMU: inserted, applied at its stamp, and the 20 IMU
// samples since then re-propagated (with the other poses in that window re-applied, as in flight).
void BM_DelayedPoseUpdate(benchmark::State& state) {
  double t;
  Ekf ekf = WarmFilter(&t);
  for (auto _ : state) {
    state.PauseTiming();
    for (int k = 0; k < 7; ++k) {  // the IMU between two poses at 30 Hz
      t += 0.005;
      ekf.AddImu(ImuAt(t));
    }
    const PoseMeasurement m = PoseAt(t - 0.1, ekf.estimate());
    state.ResumeTiming();
    benchmark::DoNotOptimize(ekf.AddPose(m));
  }
  if (ekf.state() != FilterState::kRunning) state.SkipWithError("the filter stopped running");
}
BENCHMARK(BM_DelayedPoseUpdate);

}  // namespace
}  // namespace imav::ekf

BENCHMARK_MAIN();
