// imav_sim_rtf: the real-time factor of the simulator core alone, as fast as possible: physics,
// sensors and ground truth at their default rates and the camera rendered at 30 Hz (OSMesa), for
// a scripted flight (take-off, forward flight towards the façade, turns). Prints one line per run
// and the median.
// Usage: GALLIUM_DRIVER=llvmpipe LP_NUM_THREADS=0 imav_sim_rtf [sim_seconds=20] [runs=5] [render=1]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "imav_common/config_paths.h"
#include "imav_sim/simulator.h"

using namespace imav;
using namespace imav::sim;

namespace {

// Wall seconds to simulate `sim_seconds`; false if the renderer failed.
bool RunOnce(double sim_seconds, bool render, double* wall_seconds, size_t* images) {
  const Arena arena = LoadArena(DefaultArenaPath());
  const CameraModel camera = LoadCameraInfoYaml(DefaultCameraInfoPath());
  const CameraMount mount = LoadCameraMount(DefaultCameraMountPath());
  std::unique_ptr<Renderer> renderer;
  if (render) {
    std::string error;
    renderer = MakeOsMesaRenderer(arena, camera, &error);
    if (!renderer) {
      std::fprintf(stderr, "imav_sim_rtf: no renderer: %s\n", error.c_str());
      return false;
    }
  }
  Simulator sim(arena, camera, mount, SimulatorConfig(), std::move(renderer));
  PeriodOutput out;
  *images = 0;
  const auto start = std::chrono::steady_clock::now();
  sim.Takeoff();
  while (sim.Now() < sim_seconds) {
    if (sim.State() == FlightState::kHovering || sim.State() == FlightState::kFlying) {
      // Forward at a third of the tilt, a slow weave left and right.
      VelocityCommand c;
      c.linear_x = 0.3;
      c.angular_z = (static_cast<int>(sim.Now()) % 4 < 2) ? 0.2 : -0.2;
      sim.SetCommand(c);
    }
    sim.RunPeriod(&out);
    if (out.has_frame && out.frame.rendered) ++*images;
    if (out.has_frame && render && !out.frame.rendered) {
      std::fprintf(stderr, "imav_sim_rtf: render failed: %s\n", out.frame.render_error.c_str());
      return false;
    }
  }
  *wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  const double sim_seconds = argc > 1 ? std::atof(argv[1]) : 20.0;
  const int runs = argc > 2 ? std::atoi(argv[2]) : 5;
  const bool render = argc > 3 ? std::atoi(argv[3]) != 0 : true;
  if (!(sim_seconds > 0) || runs < 1) {
    std::fprintf(stderr, "usage: imav_sim_rtf [sim_seconds > 0] [runs >= 1] [render 0|1]\n");
    return 2;
  }
  std::vector<double> rtf;
  for (int i = 0; i < runs; ++i) {
    double wall = 0;
    size_t images = 0;
    if (!RunOnce(sim_seconds, render, &wall, &images)) return 1;
    rtf.push_back(sim_seconds / wall);
    std::printf("run %d: %.1f sim s in %.3f wall s, %zu images: real-time factor %.1f\n", i + 1, sim_seconds, wall,
                images, rtf.back());
  }
  std::sort(rtf.begin(), rtf.end());
  std::printf("median real-time factor (%s): %.1f\n", render ? "camera rendered at 30 Hz" : "no rendering",
              rtf[rtf.size() / 2]);
  return 0;
}
