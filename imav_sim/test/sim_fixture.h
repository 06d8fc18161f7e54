// Shared helpers of the simulator's tests: the shared arena and camera, and a few flight manoeuvres
// driven through the simulator's public interface only.
#pragma once

#include <functional>
#include <memory>

#include "imav_common/config_paths.h"
#include "imav_sim/simulator.h"

namespace imav::sim::test {

struct World {
  Arena arena = LoadArena(DefaultArenaPath());
  CameraModel camera = LoadCameraInfoYaml(DefaultCameraInfoPath());
  CameraMount mount = LoadCameraMount(DefaultCameraMountPath());
};

inline const World& SharedWorld() {
  static const World world;
  return world;
}

inline std::unique_ptr<Simulator> MakeSim(const SimulatorConfig& config, std::unique_ptr<Renderer> renderer = nullptr) {
  const World& w = SharedWorld();
  return std::make_unique<Simulator>(w.arena, w.camera, w.mount, config, std::move(renderer));
}

// Runs physics steps until `done` or `max_seconds` of sim time passed; true if `done`.
inline bool StepUntil(Simulator* sim, const std::function<bool()>& done, double max_seconds,
                      PeriodOutput* out = nullptr) {
  PeriodOutput scratch;
  PeriodOutput* o = out ? out : &scratch;
  const double end = sim->Now() + max_seconds;
  while (sim->Now() < end) {
    if (done()) return true;
    sim->Step(o);
    if (!out) scratch.Clear();
  }
  return done();
}

inline bool TakeOffAndHover(Simulator* sim) {
  if (!sim->Takeoff().accepted) return false;
  return StepUntil(sim, [&] { return sim->State() == FlightState::kHovering; }, 10.0);
}

inline VelocityCommand Command(double x, double y, double z, double yaw) {
  VelocityCommand c;
  c.linear_x = x;
  c.linear_y = y;
  c.linear_z = z;
  c.angular_z = yaw;
  return c;
}

}  // namespace imav::sim::test
