// The detector on the simulator's rendered images (OSMesa renderer of imav_sim), against corners
// projected from the arena: recall, corner accuracy, ids, partial frames and negatives.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

#include "imav_detector/landmark_detector.h"
#include "rendered_scenes.h"

namespace imav::detector {
namespace {

using test::SceneRenderer;
using test::TruthFrame;
using test::ViewPose;

// Frames "fully in view" for the recall test keep this clear of the border, so the partial-frame
// policy (border_margin_px) does not decide them.
constexpr double kRecallMargin = 4.0;

// A pose in front of the façade, turned roughly towards it (the camera's field is 69 deg wide).
ViewPose RandomPose(std::mt19937* rng, double min_distance, double max_distance) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  ViewPose p;
  p.distance = min_distance + (max_distance - min_distance) * u(*rng);
  p.lateral = -4.0 + 8.0 * u(*rng);
  p.height = 0.8 + 1.6 * u(*rng);
  const double towards_centre = std::atan2(0.25 - p.lateral, p.distance) * 180.0 / M_PI;
  p.yaw_deg = towards_centre - 20.0 + 40.0 * u(*rng);
  p.pitch_deg = -8.0 + 16.0 * u(*rng);
  return p;
}

// The simulator's lighting range: dim to bright ambient, sun on or off the façade, exposure and
// sensor noise.
sim::RenderSettings RandomLighting(std::mt19937* rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  sim::RenderSettings s;
  s.ambient = 0.35 + 0.55 * u(*rng);
  s.sun = 0.6 * u(*rng);
  s.sun_direction = Eigen::Vector3d(u(*rng) < 0.5 ? -0.4 : 0.6, -0.6 + 1.2 * u(*rng), -0.8).normalized();
  s.exposure = 0.75 + 0.55 * u(*rng);
  s.noise_sigma = 5.0 * u(*rng);
  return s;
}

class RenderedDetection : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { scenes_ = std::make_unique<SceneRenderer>(); }
  static void TearDownTestSuite() { scenes_.reset(); }

  std::vector<FrameDetection> Detect(SceneRenderer* scenes, const ViewPose& pose, const sim::RenderSettings& s,
                                     uint64_t seed) {
    if (!detector_) detector_ = std::make_unique<LandmarkDetector>(test::SimulatorOptions(), scenes->camera());
    std::vector<uint8_t> pixels = scenes->Render(pose, s, seed);
    const cv::Mat rgb(scenes->camera().height, scenes->camera().width, CV_8UC3, pixels.data());
    std::vector<FrameDetection> out;
    std::string error;
    EXPECT_TRUE(detector_->Detect(rgb, &out, &error)) << error;
    return out;
  }

  static std::unique_ptr<SceneRenderer> scenes_;
  std::unique_ptr<LandmarkDetector> detector_;
};

std::unique_ptr<SceneRenderer> RenderedDetection::scenes_;

// The largest error of the detection's valid corners (partial frames report only those).
double MaxCornerError(const FrameDetection& d, const TruthFrame& t) {
  double e = 0.0;
  for (int k = 0; k < 4; ++k) {
    if (d.corner_valid[k]) e = std::max(e, (d.corners_raw[k] - t.corners[k]).norm());
  }
  return e;
}

// The smallest distance of a valid corner to any corner of `t`.
double MinCornerDistance(const FrameDetection& d, const TruthFrame& t) {
  double e = 1e300;
  for (int k = 0; k < 4; ++k) {
    for (int j = 0; j < 4; ++j) {
      if (d.corner_valid[k]) e = std::min(e, (d.corners_raw[k] - t.corners[j]).norm());
    }
  }
  return e;
}

TEST_F(RenderedDetection, FindsFramesInViewWithSubpixelCornersAndRightIds) {
  std::mt19937 rng(20160101);
  int wanted = 0, found = 0, corners = 0;
  double squared = 0.0;
  for (int i = 0; i < 160; ++i) {
    const ViewPose pose = RandomPose(&rng, 2.0, 15.0);
    const sim::RenderSettings lighting = RandomLighting(&rng);
    const auto detections = Detect(scenes_.get(), pose, lighting, i);
    const auto truth = scenes_->Truth(pose, kRecallMargin);
    for (const FrameDetection& d : detections) {
      const TruthFrame& own = truth[d.id == kDoorId ? 0 : 1];
      const TruthFrame& other = truth[d.id == kDoorId ? 1 : 0];
      ASSERT_TRUE(d.id == kDoorId || d.id == kWindowId) << d.id;
      // Never swapped, never somewhere else: the corners are the frame's own.
      EXPECT_LT(MaxCornerError(d, own), 2.0) << "frame " << i << " " << d.id;
      EXPECT_GT(MinCornerDistance(d, other), 10.0) << "frame " << i << " " << d.id;
      EXPECT_GT(d.score, 0.0);
      EXPECT_LE(d.score, 1.0);
      for (int k = 0; k < 4; ++k) {
        // A frame wholly in view has every corner measured; one cut by the border only those in view.
        if (own.fully_in_view) {
          EXPECT_TRUE(d.corner_valid[k]) << "frame " << i << " " << d.id << " corner " << k;
        }
        EXPECT_TRUE(std::isfinite(d.sigma_px[k]) && d.sigma_px[k] > 0.0);
        Eigen::Vector2d ideal;
        ASSERT_TRUE(scenes_->camera().UndistortPixel(d.corners_raw[k], &ideal));
        EXPECT_LT((ideal - d.corners_undistorted[k]).norm(), 1e-6);
      }
    }
    for (const TruthFrame& t : truth) {
      if (!t.fully_in_view || t.height_px < 40.0) continue;
      ++wanted;
      for (const FrameDetection& d : detections) {
        if (d.id != t.id) continue;
        ++found;
        for (int k = 0; k < 4; ++k) squared += (d.corners_raw[k] - t.corners[k]).squaredNorm(), ++corners;
      }
    }
  }
  ASSERT_GT(wanted, 150) << "too few frames in view to judge the recall";
  EXPECT_GE(found, 0.99 * wanted) << found << " of " << wanted;
  const double rms = std::sqrt(squared / std::max(1, corners));
  EXPECT_LE(rms, 0.5) << "corner RMS over " << corners << " corners";
  RecordProperty("recall", std::to_string(found) + "/" + std::to_string(wanted));
  RecordProperty("corner_rms_px", std::to_string(rms));
}

// With motion blur (the simulator stamps an image at mid-exposure) the corners are those of the
// exposure's middle: a symmetric smear moves the edges' half-way crossings by nothing.
TEST_F(RenderedDetection, MotionBlurredFramesGiveMidExposureCorners) {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int corners = 0, wanted = 0, found = 0;
  double squared = 0.0;
  for (int i = 0; i < 30; ++i) {
    const ViewPose mid = RandomPose(&rng, 4.0, 12.0);
    // Up to 0.1 m sideways and 0.6 deg of yaw during the exposure (3 m/s, 30 deg/s over 33 ms).
    const ViewPose half{0.0, 0.05 * u(rng), 0.02 * u(rng), 0.3 * u(rng), 0.2 * u(rng)};
    const ViewPose start{mid.distance, mid.lateral - half.lateral, mid.height - half.height, mid.yaw_deg - half.yaw_deg,
                         mid.pitch_deg - half.pitch_deg};
    const ViewPose end{mid.distance, mid.lateral + half.lateral, mid.height + half.height, mid.yaw_deg + half.yaw_deg,
                       mid.pitch_deg + half.pitch_deg};
    sim::RenderSettings s = RandomLighting(&rng);
    s.motion_blur_samples = 8;
    if (!detector_) detector_ = std::make_unique<LandmarkDetector>(test::SimulatorOptions(), scenes_->camera());
    std::vector<uint8_t> pixels = scenes_->RenderMoving(start, end, s, 3000 + i);
    const cv::Mat rgb(scenes_->camera().height, scenes_->camera().width, CV_8UC3, pixels.data());
    std::vector<FrameDetection> out;
    std::string error;
    ASSERT_TRUE(detector_->Detect(rgb, &out, &error)) << error;
    for (const TruthFrame& t : scenes_->Truth(mid, kRecallMargin)) {
      if (!t.fully_in_view || t.height_px < 40.0) continue;
      ++wanted;
      for (const FrameDetection& d : out) {
        if (d.id != t.id) continue;
        ++found;
        for (int k = 0; k < 4; ++k) squared += (d.corners_raw[k] - t.corners[k]).squaredNorm(), ++corners;
      }
    }
  }
  ASSERT_GT(wanted, 30);
  EXPECT_GE(found, 0.95 * wanted) << found << " of " << wanted;
  EXPECT_LE(std::sqrt(squared / std::max(1, corners)), 0.5);
}

// The coarse search's binning is a speed knob, not an accuracy one: refinement is at full resolution.
TEST_F(RenderedDetection, EveryCoarseScaleFindsTheSameCorners) {
  const ViewPose pose{9.0, 0.5, 1.5, 4.0, 1.0};
  const auto truth = scenes_->Truth(pose, kRecallMargin);
  std::vector<uint8_t> pixels = scenes_->Render(pose, sim::RenderSettings(), 11);
  const cv::Mat rgb(scenes_->camera().height, scenes_->camera().width, CV_8UC3, pixels.data());
  for (int scale = 1; scale <= 4; ++scale) {
    DetectorOptions options = test::SimulatorOptions();
    options.coarse_scale = scale;
    LandmarkDetector detector(options, scenes_->camera());
    std::vector<FrameDetection> out;
    std::string error;
    ASSERT_TRUE(detector.Detect(rgb, &out, &error)) << error;
    ASSERT_EQ(out.size(), 2u) << "coarse_scale " << scale;
    for (const FrameDetection& d : out) {
      EXPECT_LT(MaxCornerError(d, truth[d.id == kDoorId ? 0 : 1]), 0.6) << "coarse_scale " << scale << " " << d.id;
    }
  }
}

// Close to the façade and turned, the frames are cut by the image border: only the corners in
// view may be reported, each where it is (within 2 px, as for whole frames) and of the right identity.
TEST_F(RenderedDetection, PartialFramesReportOnlyCornersInViewWhereTheyAre) {
  std::mt19937 rng(7);
  int partial = 0;
  for (int i = 0; i < 60; ++i) {
    const ViewPose pose = RandomPose(&rng, 2.0, 5.0);
    const auto truth = scenes_->Truth(pose, 0.0);
    const auto detections = Detect(scenes_.get(), pose, RandomLighting(&rng), 1000 + i);
    for (const TruthFrame& t : truth) {
      if (!t.partly_in_view) continue;
      ++partial;
      for (const FrameDetection& d : detections) {
        if (d.id != t.id) continue;
        for (int k = 0; k < 4; ++k) {
          if (!d.corner_valid[k]) continue;
          EXPECT_TRUE(scenes_->camera().InImage(t.corners[k])) << "frame " << i << " " << t.id << " corner " << k;
          EXPECT_LT((d.corners_raw[k] - t.corners[k]).norm(), 2.0) << "frame " << i << " " << t.id << " corner " << k;
        }
      }
    }
  }
  EXPECT_GT(partial, 30);
}

// The façade with its frames painted over (wall colour), plus red and blue objects that are not
// frames: a crate and a box on the deck, a solid red sign on the façade. Every detection is false.
TEST_F(RenderedDetection, NegativesGiveAtMostOnePercentFalseDetections) {
  Arena arena = scenes_->arena();
  const Eigen::Vector3d red = arena.door.colour, blue = arena.window.colour;
  arena.door.colour = arena.wall_colour;
  arena.window.colour = arena.wall_colour;
  SceneRenderer plain(arena);
  const double fx = arena.FacadeX();
  std::vector<sim::Distractor> distractors = {
      {{fx - 5.0, 2.5, 0.0}, {fx - 4.5, 3.0, 0.5}, red},
      {{fx - 3.5, -3.0, 0.0}, {fx - 3.0, -2.5, 0.8}, blue},
      {{fx - 0.02, -0.4, 0.9}, {fx, 0.4, 1.9}, red},    // filled red rectangle, no dark opening
      {{fx - 0.02, -3.6, 1.2}, {fx, -2.8, 2.0}, blue},  // filled blue rectangle
  };
  std::mt19937 rng(99);
  int frames = 0, false_detections = 0;
  for (int i = 0; i < 90; ++i) {
    sim::RenderSettings lighting = RandomLighting(&rng);
    if (i % 3 != 0) lighting.distractors = distractors;  // a third without: the bare façade
    const auto detections = Detect(&plain, RandomPose(&rng, 2.0, 15.0), lighting, 2000 + i);
    ++frames;
    false_detections += static_cast<int>(detections.size());
  }
  EXPECT_LE(false_detections, 0.01 * frames) << false_detections << " false detections in " << frames << " frames";
}

}  // namespace
}  // namespace imav::detector
