// Cost of the mission's work per control period: one controller update, one state machine step
// (aligning, the busiest state). Run: imav_mission_benchmark --benchmark_min_time=0.5
#include <benchmark/benchmark.h>

#include "imav_common/config_paths.h"
#include "imav_mission/state_machine.h"

namespace imav::mission {
namespace {

void BM_ControllerUpdate(benchmark::State& bench) {
  PositionController controller(ControllerGains{}, DroneLimits{});
  State state;
  Target target;
  target.position = Eigen::Vector3d(3.0, -1.0, 1.5);
  target.yaw = 0.3;
  for (auto _ : bench) {
    state.position.x() += 1e-6;  // a new input every time
    benchmark::DoNotOptimize(controller.Update(state, target, 1.0 / 30.0));
  }
}
BENCHMARK(BM_ControllerUpdate);

void BM_StateMachineStepAligning(benchmark::State& bench) {
  const Arena arena = LoadArena(DefaultArenaPath());
  MissionSpec spec = LoadMissionSpec(std::string(IMAV_MISSION_CONFIG_DIR) + "/mission.yaml", arena);
  spec.safety.mission_timeout_s = 1e12;  // the drone never reaches the point: it keeps aligning
  for (Behaviour& b : spec.behaviours) b.timeout_s = 1e12;
  StateMachine mission(spec, arena, DroneLimits{});
  Observation o;
  o.have_estimate = true;
  o.health = FilterHealth::kRunning;
  o.position_sigma = 0.02;
  o.flight = Flight::kFlying;
  o.estimate.position = Eigen::Vector3d(2.0, 0.0, 1.0);
  for (int i = 0; i < 5 && mission.state() != MissionState::kAlign; ++i) {
    o.t += 1.0 / 30.0;
    o.last_image = o.window_seen = o.door_seen = o.t;
    mission.Step(o);
  }
  if (mission.state() != MissionState::kAlign) {
    bench.SkipWithError("the mission did not reach align_with_entry");
    return;
  }
  for (auto _ : bench) {
    o.t += 1.0 / 30.0;
    o.last_image = o.window_seen = o.door_seen = o.t;
    benchmark::DoNotOptimize(mission.Step(o));
  }
}
BENCHMARK(BM_StateMachineStepAligning);

}  // namespace
}  // namespace imav::mission

BENCHMARK_MAIN();
