// Physics and sensor cost of the simulator core, per physics step and per camera period.
// Run: imav_sim_benchmark --benchmark_min_time=1 --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "imav_common/config_paths.h"
#include "imav_sim/corner_truth.h"
#include "imav_sim/physics.h"
#include "imav_sim/simulator.h"

namespace {

using namespace imav;
using namespace imav::sim;

struct World {
  Arena arena = LoadArena(DefaultArenaPath());
  CameraModel camera = LoadCameraInfoYaml(DefaultCameraInfoPath());
  CameraMount mount = LoadCameraMount(DefaultCameraMountPath());
};
const World& TheWorld() {
  static const World w;
  return w;
}

// A simulator in forward flight 2 m in front of the façade: contacts checked, nothing touching.
std::unique_ptr<Simulator> Flying() {
  const World& w = TheWorld();
  SimulatorConfig c;
  c.start_position = {w.arena.FacadeX() - 6.0, 0.0, 0.0};
  auto sim = std::make_unique<Simulator>(w.arena, w.camera, w.mount, c, nullptr);
  sim->Takeoff();
  PeriodOutput out;
  while (sim->State() != FlightState::kHovering) sim->RunPeriod(&out);
  VelocityCommand cmd;
  cmd.linear_x = 0.2;
  cmd.angular_z = 0.1;
  sim->SetCommand(cmd);
  return sim;
}

// The rigid body alone, hovering in the open: drag, thrust, torque, contact tests against floor
// and house, dWorldStep.
void BM_PhysicsStep(benchmark::State& state) {
  Physics physics(TheWorld().arena, AirframeParams(), 1e-3);
  physics.SetPose({4.0, 0.0, 1.0}, Eigen::Quaterniond::Identity());
  const double hover = AirframeParams().mass * AirframeParams().gravity;
  for (auto _ : state) {
    physics.Step(hover, Eigen::Vector3d::Zero(), nullptr);
    benchmark::DoNotOptimize(physics.State());
  }
}
BENCHMARK(BM_PhysicsStep);

// The same body resting on the floor (four contact joints every step).
void BM_PhysicsStepOnGround(benchmark::State& state) {
  Physics physics(TheWorld().arena, AirframeParams(), 1e-3);
  physics.SetPose({0.0, 0.0, AirframeParams().hull_size.z() / 2}, Eigen::Quaterniond::Identity());
  std::vector<ContactBegin> begun;
  for (auto _ : state) {
    begun.clear();
    physics.Step(0.0, Eigen::Vector3d::Zero(), &begun);
    benchmark::DoNotOptimize(physics.State());
  }
}
BENCHMARK(BM_PhysicsStepOnGround);

// One full simulator step in flight: firmware, physics, estimator, sensors when due.
void BM_SimulatorStep(benchmark::State& state) {
  auto sim = Flying();
  PeriodOutput out;
  for (auto _ : state) {
    sim->Step(&out);
    if (out.imu.size() > 100) out.Clear();
  }
}
BENCHMARK(BM_SimulatorStep);

// One camera period (1/30 s: 33-34 steps, every sensor, ground-truth corners) without rendering.
void BM_CameraPeriodWithoutImage(benchmark::State& state) {
  auto sim = Flying();
  PeriodOutput out;
  for (auto _ : state) sim->RunPeriod(&out);
  state.counters["sim_s_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()) / 30.0, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_CameraPeriodWithoutImage);

void BM_GroundTruthCorners(benchmark::State& state) {
  const World& w = TheWorld();
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translation() = Eigen::Vector3d(2.0, 0.0, 1.2);
  const Eigen::Isometry3d optical = base * w.mount.BaseToOptical();
  for (auto _ : state) benchmark::DoNotOptimize(ProjectCorners(w.arena, w.camera, optical));
}
BENCHMARK(BM_GroundTruthCorners);

}  // namespace

BENCHMARK_MAIN();
