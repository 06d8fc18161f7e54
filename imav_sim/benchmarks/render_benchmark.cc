// Render time per 640x360 frame (with and without sensor noise) and the distortion remap alone.
// Run: GALLIUM_DRIVER=llvmpipe LP_NUM_THREADS=0 imav_sim_render_benchmark --benchmark_min_time=2
// (LP_NUM_THREADS=0 rasterises in the calling thread: one core). NearFacade: 2 m in front of the
// window, the house filling the view, with the default noise.
#include <benchmark/benchmark.h>

#include "imav_common/config_paths.h"
#include "imav_sim/render/distortion_map.h"
#include "imav_sim/renderer.h"

namespace {

using imav::sim::RenderSettings;

Eigen::Isometry3d TakeoffView() {
  const imav::CameraMount mount = imav::LoadCameraMount(imav::DefaultCameraMountPath());
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translation() = Eigen::Vector3d(0.0, 0.0, 1.0);
  return base * mount.BaseToOptical();
}

// Two metres in front of the window, where the house fills the view (the mission's approach).
Eigen::Isometry3d NearFacadeView() {
  const imav::Arena arena = imav::LoadArena(imav::DefaultArenaPath());
  const imav::CameraMount mount = imav::LoadCameraMount(imav::DefaultCameraMountPath());
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translation() = arena.window.OpeningCentre(arena.FacadeX()) - Eigen::Vector3d(2.0, 0.0, 0.0);
  return base * mount.BaseToOptical();
}

void RenderFrame(benchmark::State& state, double noise_sigma, const Eigen::Isometry3d& pose) {
  std::string error;
  auto renderer = imav::sim::MakeOsMesaRenderer(imav::LoadArena(imav::DefaultArenaPath()),
                                                imav::LoadCameraInfoYaml(imav::DefaultCameraInfoPath()), &error);
  if (!renderer) {
    state.SkipWithError(error.c_str());
    return;
  }
  RenderSettings settings;
  settings.noise_sigma = noise_sigma;
  std::vector<uint8_t> rgb;
  uint64_t seed = 0;
  for (auto _ : state) {
    if (!renderer->Render(pose, pose, settings, ++seed, &rgb, &error)) {
      state.SkipWithError(error.c_str());
      return;
    }
    benchmark::DoNotOptimize(rgb.data());
  }
}

void BM_RenderFrameNoNoise(benchmark::State& state) { RenderFrame(state, 0.0, TakeoffView()); }
void BM_RenderFrameWithNoise(benchmark::State& state) { RenderFrame(state, 2.0, TakeoffView()); }
void BM_RenderFrameNearFacade(benchmark::State& state) { RenderFrame(state, 2.0, NearFacadeView()); }

// The remap of a frame with noise sigma state.range(0) grey levels by RemapPath state.range(1)
// (2 = kAvx2, 1 = kSsse3, 0 = kScalar; -1 = the one Apply picks on this CPU).
void BM_DistortionRemap(benchmark::State& state) {
  imav::sim::DistortionMap map;
  std::string error;
  if (!imav::sim::DistortionMap::Build(imav::LoadCameraInfoYaml(imav::DefaultCameraInfoPath()), 1.0, &map, &error)) {
    state.SkipWithError(error.c_str());
    return;
  }
  const auto path = state.range(1) < 0 ? imav::sim::DistortionMap::BestPath()
                                       : static_cast<imav::sim::RemapPath>(state.range(1));
  if (!imav::sim::DistortionMap::Supported(path)) {
    state.SkipWithError("this CPU does not run that remap path");
    return;
  }
  std::vector<uint8_t> pinhole(static_cast<size_t>(map.pinhole().width) * map.pinhole().height * 4);
  for (size_t i = 0; i < pinhole.size(); ++i) pinhole[i] = static_cast<uint8_t>(i * 7);
  std::vector<uint8_t> rgb(static_cast<size_t>(map.width()) * map.height() * 3);
  const imav::sim::SensorNoise noise(static_cast<double>(state.range(0)));
  uint64_t seed = 0;
  for (auto _ : state) {
    map.Apply(pinhole.data(), state.range(0) > 0 ? &noise : nullptr, ++seed, rgb.data(), path);
    benchmark::DoNotOptimize(rgb.data());
  }
}

// A frame with the camera effects (render/shutter_remap.h) at the take-off view. state.range(0)
// picks them: 0 none (the plain renderer: BM_RenderFrameWithNoise's frame); 1 rolling shutter;
// 2 image motion blur, up to 8 taps; 3 vignetting; 4 an auto-exposure gain of 1.2; 5 all of them,
// as the ardrone2 profile has them (up to 4 taps). state.range(1) the motion: 0 hovering
// (0.1 rad/s of yaw); 1 a manoeuvre (0.5 rad/s of yaw, 0.3 of pitch and 1 m/s forward); 2 fast
// (1.5 rad/s of yaw). The renderer has the margin the ardrone2 settings need whenever an effect
// that moves pixels is on.
void BM_RenderFrameEffects(benchmark::State& state) {
  RenderSettings settings;
  const int effect = static_cast<int>(state.range(0));
  if (effect == 1 || effect == 5) settings.rolling_shutter_readout = 0.027;
  if (effect == 2 || effect == 5) settings.image_motion_blur = true, settings.exposure_time = 0.010;
  if (effect == 3 || effect == 5) settings.vignetting = 0.3;
  if (effect == 5) settings.image_motion_blur_max_taps = 4;
  imav::sim::FrameEffects effects;
  if (effect == 4 || effect == 5) effects.gain = 1.2;
  const imav::CameraModel camera = imav::LoadCameraInfoYaml(imav::DefaultCameraInfoPath());
  imav::sim::RendererOptions options;
  options.margin = imav::sim::RenderMargin(settings, camera.K(0, 0));
  std::string error;
  auto renderer = imav::sim::MakeOsMesaRenderer(imav::LoadArena(imav::DefaultArenaPath()), camera, options, &error);
  if (!renderer) {
    state.SkipWithError(error.c_str());
    return;
  }
  const Eigen::Isometry3d pose = TakeoffView();
  const Eigen::Vector3d rates[3] = {{0, -0.1, 0}, {-0.3, -0.5, 0}, {0, -1.5, 0}};  // optical frame
  const Eigen::Vector3d velocity = state.range(1) == 1 ? Eigen::Vector3d(1, 0, 0) : Eigen::Vector3d::Zero();
  const Eigen::Vector3d omega = rates[state.range(1)];
  imav::sim::ExposureMotion motion;
  motion.start = -0.02, motion.step = 0.001;
  for (int i = 0; i <= 40; ++i) {
    const double t = motion.start + i * motion.step;
    Eigen::Isometry3d p = pose;
    p.linear() = pose.linear() * Eigen::AngleAxisd(omega.norm() * t, omega.normalized()).toRotationMatrix();
    p.translation() += velocity * t;
    motion.poses.push_back(p);
  }
  effects.motion = &motion;
  std::vector<uint8_t> rgb;
  uint64_t seed = 0;
  for (auto _ : state) {
    int slot = 0;
    if (!renderer->Draw(pose, pose, settings, &slot, &error)) {
      state.SkipWithError(error.c_str());
      return;
    }
    renderer->Develop(slot, settings, effects, ++seed, &rgb);
    benchmark::DoNotOptimize(rgb.data());
  }
}

BENCHMARK(BM_RenderFrameNoNoise)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_RenderFrameWithNoise)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_RenderFrameNearFacade)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_RenderFrameEffects)
    ->ArgsProduct({{0, 1, 2, 3, 4, 5}, {0, 1, 2}})
    ->ArgNames({"effect", "motion"})
    ->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_DistortionRemap)
    ->ArgsProduct({{0, 2}, {-1, 0, 1, 2}})
    ->ArgNames({"sigma", "path"})
    ->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace

BENCHMARK_MAIN();
