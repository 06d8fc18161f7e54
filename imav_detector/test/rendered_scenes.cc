#include "rendered_scenes.h"

#include <algorithm>
#include <stdexcept>

#include "imav_common/config_paths.h"

namespace imav::detector::test {

SceneRenderer::SceneRenderer() : SceneRenderer(LoadArena(DefaultArenaPath())) {}

SceneRenderer::SceneRenderer(const Arena& arena)
    : arena_(arena), camera_(LoadCameraInfoYaml(DefaultCameraInfoPath())), mount_(LoadCameraMount(DefaultCameraMountPath())) {
  std::string error;
  renderer_ = sim::MakeOsMesaRenderer(arena_, camera_, &error);
  if (!renderer_) throw std::runtime_error("no renderer: " + error);
}

Eigen::Isometry3d SceneRenderer::OpticalInWorld(const ViewPose& pose) const {
  constexpr double kDeg = M_PI / 180.0;
  Eigen::Isometry3d body = Eigen::Isometry3d::Identity();
  body.translation() = Eigen::Vector3d(arena_.FacadeX() - pose.distance, pose.lateral, pose.height);
  body.linear() = RotationFromRpy(0.0, pose.pitch_deg * kDeg, pose.yaw_deg * kDeg);
  return body * mount_.BaseToOptical();
}

std::vector<TruthFrame> SceneRenderer::Truth(const ViewPose& pose, double margin) const {
  const Eigen::Isometry3d world_to_optical = OpticalInWorld(pose).inverse();
  std::vector<TruthFrame> out;
  for (const Landmark* lm : arena_.Landmarks()) {
    TruthFrame t;
    t.id = lm->id;
    bool projected = true;
    for (int k = 0; k < 4; ++k) projected &= camera_.Project(world_to_optical * lm->outer_corners[k], &t.corners[k]);
    // The outline, sampled densely: with distortion its sides are curves, not the corners' chords.
    int inside = 0, clear = 0, total = 0;
    for (int k = 0; k < 4; ++k) {
      for (int j = 0; j < 50; ++j) {
        const Eigen::Vector3d p = lm->outer_corners[k] + (lm->outer_corners[(k + 1) % 4] - lm->outer_corners[k]) * (j / 50.0);
        Eigen::Vector2d px;
        ++total;
        if (!camera_.Project(world_to_optical * p, &px)) continue;
        inside += camera_.InImage(px);
        clear += camera_.InImage(px, margin);
      }
    }
    t.fully_in_view = projected && clear == total;
    t.partly_in_view = inside > 0 && inside < total;
    t.height_px = std::min((t.corners[3] - t.corners[0]).norm(), (t.corners[2] - t.corners[1]).norm());
    out.push_back(t);
  }
  return out;
}

std::vector<uint8_t> SceneRenderer::Render(const ViewPose& pose, const sim::RenderSettings& settings, uint64_t seed) {
  return RenderMoving(pose, pose, settings, seed);
}

std::vector<uint8_t> SceneRenderer::RenderMoving(const ViewPose& start, const ViewPose& end,
                                                 const sim::RenderSettings& settings, uint64_t seed) {
  std::vector<uint8_t> rgb;
  std::string error;
  if (!renderer_->Render(OpticalInWorld(end), OpticalInWorld(start), settings, seed, &rgb, &error)) {
    throw std::runtime_error("render: " + error);
  }
  return rgb;
}

}  // namespace imav::detector::test
