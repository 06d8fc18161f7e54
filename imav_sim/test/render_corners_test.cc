// The test every PnP number rests on: the frame corners measured in rendered images land where
// CameraModel::Project (with distortion) puts the arena's outer corners, within 0.5 px.
#include <gtest/gtest.h>

#include <iostream>

#include "render_corner_measure.h"
#include "render_test_util.h"

namespace imav::sim {
namespace {

using test::Models;

struct BodyPose {
  double x, y, z, yaw_deg, pitch_deg;
};

// Whether the whole frame, with its surroundings, is inside the image: its corners and edge
// midpoints projected at least 12 px from the border (gating only; the test measures from pixels).
bool FrameInView(const Models& m, const Landmark& lm, const Eigen::Isometry3d& optical_in_world) {
  for (int c = 0; c < 4; ++c) {
    for (double t : {0.0, 0.5}) {
      const Eigen::Vector3d p = (1 - t) * lm.outer_corners[c] + t * lm.outer_corners[(c + 1) % 4];
      Eigen::Vector2d px;
      if (!m.camera.Project(optical_in_world.inverse() * p, &px) || !m.camera.InImage(px, 12.0)) return false;
    }
  }
  return true;
}

TEST(RenderCornersTest, MeasuredCornersMatchTheProjectedArenaWithinHalfAPixel) {
  Models m;
  std::string error;
  auto renderer = MakeOsMesaRenderer(m.arena, m.camera, &error);
  ASSERT_TRUE(renderer) << error;
  const double fx = m.arena.FacadeX() - 0.21;  // base_link x putting the lens at the façade
  // Near and far, off-axis, yawed and pitched: distance from the lens to the façade is fx - x.
  const std::vector<BodyPose> poses = {
      {fx - 15.0, 0.25, 1.2, 2.0, 1.0},  {fx - 12.0, -0.8, 1.5, -3.0, -2.0}, {fx - 10.0, 0.0, 1.0, 0.0, 0.0},
      {fx - 8.0, 0.5, 1.4, -3.0, -2.0},   {fx - 6.0, -3.0, 1.6, -8.0, 3.0},   {fx - 6.0, 3.5, 1.0, 10.0, -4.0},
      {fx - 4.5, 2.1, 1.05, 3.0, 4.0},    {fx - 3.0, -1.4, 1.5, -2.0, 2.0},  {fx - 2.3, -1.5, 1.5, 3.0, 1.0},
      {fx - 4.2, 1.9, 1.05, -4.0, 1.5},
  };
  int frames_checked = 0, near_frames = 0, far_frames = 0;
  double worst = 0.0;
  for (const BodyPose& b : poses) {
    const Eigen::Isometry3d pose = test::OpticalInWorld(m, b.x, b.y, b.z, b.yaw_deg, b.pitch_deg);
    test::Image image{m.camera.width, m.camera.height, {}};
    ASSERT_TRUE(renderer->Render(pose, pose, test::NoiseFree(), 1, &image.rgb, &error)) << error;
    int in_view = 0;
    for (const Landmark* lm : m.arena.Landmarks()) {
      if (!FrameInView(m, *lm, pose)) continue;
      ++in_view;
      const double distance = m.arena.FacadeX() - pose.translation().x();
      SCOPED_TRACE(lm->id + " from " + std::to_string(distance) + " m, body (" + std::to_string(b.x) + ", " +
                   std::to_string(b.y) + ", " + std::to_string(b.z) + ") yaw " + std::to_string(b.yaw_deg) +
                   " pitch " + std::to_string(b.pitch_deg));
      test::MeasuredFrame measured;
      std::string why;
      ASSERT_TRUE(test::MeasureFrame(image, m.camera, lm->id == "door", &measured, &why)) << why;
      for (int side = 0; side < 4; ++side) {
        // The edge points lie on a straight line once undistorted: the render's geometry is a
        // pinhole's up to the distortion CameraModel describes.
        EXPECT_LT(measured.edge_rms[side], 0.15) << "edge " << side;
      }
      for (int c = 0; c < 4; ++c) {
        Eigen::Vector2d projected;
        ASSERT_TRUE(m.camera.Project(pose.inverse() * lm->outer_corners[c], &projected));
        const double err = (measured.corners[c] - projected).norm();
        worst = std::max(worst, err);
        EXPECT_LT(err, 0.5) << "corner " << c << " measured " << measured.corners[c].transpose() << " projected "
                            << projected.transpose();
      }
      ++frames_checked;
      near_frames += distance < 5.0;
      far_frames += distance > 11.0;
    }
    EXPECT_GE(in_view, 1) << "pose (" << b.x << ", " << b.y << ") shows no whole frame: fix the test's poses";
  }
  EXPECT_GE(frames_checked, 12);
  EXPECT_GE(near_frames, 3);
  EXPECT_GE(far_frames, 3);
  RecordProperty("worst_corner_error_px", std::to_string(worst));
  std::cout << "worst corner error " << worst << " px over " << frames_checked << " frames\n";
}

}  // namespace
}  // namespace imav::sim
