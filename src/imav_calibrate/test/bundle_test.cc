// The calibration on synthetic flights: the arena's eight corners seen through a true lens and
// mount that differ from the nominal ones, from the docs' calibration manoeuvre (distances, yaws,
// heights and lateral offsets), with the detector's noise. Cases: the ardrone2 profile's modest
// error, and the stress case of the driver's published calibration as the true lens.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cstdio>
#include <random>

#include "imav_calibrate/bundle.h"
#include "imav_common/arena.h"
#include "imav_common/config_paths.h"

namespace imav::calibrate {
namespace {

constexpr double kNoisePx = 0.3;
constexpr double kDeg = M_PI / 180.0;
constexpr double kAttitudeSigma = 0.3 * kDeg;

struct View {
  Eigen::Isometry3d world_from_base;
  CalibrationFrame frame;
};

std::vector<Eigen::Vector3d> Corners(const Arena& arena) {
  std::vector<Eigen::Vector3d> out;
  for (const Landmark* lm : arena.Landmarks())
    for (const auto& c : lm->outer_corners) out.push_back(c);
  return out;
}

// The manoeuvre: from 2 to 8 m before the façade, at three heights, five lateral offsets and yaws
// sweeping +-30 deg, with the small roll and pitch of a hovering drone.
std::vector<View> Fly(const Arena& arena, const CameraModel& lens, const CameraMount& mount, uint32_t seed,
                      bool noise = true) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> px_noise(0.0, kNoisePx), att_noise(0.0, kAttitudeSigma), tilt(0.0, 3 * kDeg);
  std::vector<View> views;
  const std::vector<Eigen::Vector3d> corners = Corners(arena);
  const double facade = arena.FacadeX();
  for (double d : {2.5, 3.5, 5.0, 6.5, 8.0})
    for (double z : {0.8, 1.4, 2.0})
      for (double y : {-3.0, -1.5, 0.0, 1.5})
        for (double yaw_deg : {-30.0, -15.0, 0.0, 15.0, 30.0}) {
          const double roll = tilt(rng), pitch = tilt(rng);
          Eigen::Isometry3d wb = Eigen::Isometry3d::Identity();
          wb.linear() = BodyRotation(roll, pitch, yaw_deg * kDeg);
          wb.translation() << facade - d, y, z;
          const Eigen::Isometry3d optical_from_world = (wb * mount.BaseToOptical()).inverse();
          View v{wb, {}};
          v.frame.stamp = static_cast<double>(views.size());
          v.frame.roll = roll + (noise ? att_noise(rng) : 0.0);
          v.frame.pitch = pitch + (noise ? att_noise(rng) : 0.0);
          v.frame.attitude_sigma = kAttitudeSigma;
          for (const auto& c : corners) {
            Eigen::Vector2d px;
            if (!lens.Project(optical_from_world * c, &px) || !lens.InImage(px, 2.0)) continue;
            if (noise) px += Eigen::Vector2d(px_noise(rng), px_noise(rng));
            v.frame.corners.push_back({c, px, kNoisePx});
          }
          if (v.frame.corners.size() >= 5) views.push_back(v);
        }
  return views;
}

std::vector<CalibrationFrame> Frames(const std::vector<View>& views) {
  std::vector<CalibrationFrame> f;
  for (const auto& v : views) f.push_back(v.frame);
  return f;
}

// Camera position RMS of PnP over the views, with the given lens assumed.
double PnpRms(const std::vector<View>& views, const CameraModel& assumed, const CameraMount& mount) {
  std::vector<Eigen::Vector3d> truth;
  for (const auto& v : views) truth.push_back((v.world_from_base * mount.BaseToOptical()).translation());
  int used = 0;
  const double rms = PnpPositionRms(assumed, Frames(views), truth, &used);
  EXPECT_EQ(used, static_cast<int>(views.size()));
  return rms;
}

struct Case {
  const char* name;
  CameraModel lens;
  CameraMount mount;
};

class Calibration : public ::testing::TestWithParam<int> {
 protected:
  void SetUp() override {
    arena_ = LoadArena(DefaultArenaPath());
    nominal_ = LoadCameraInfoYaml(DefaultCameraInfoPath());
    nominal_mount_ = LoadCameraMount(DefaultCameraMountPath());
  }
  Case Make(int which) const {
    Case c{"", nominal_, nominal_mount_};
    if (which == 0) {  // the ardrone2 profile's modest error, at the edges of its ranges
      c.name = "modest";
      c.lens.K(0, 0) *= 1.01;
      c.lens.K(1, 1) *= 0.99;
      c.lens.K(0, 2) += 5.0;
      c.lens.K(1, 2) -= 5.0;
      c.lens.D[0] += 0.02;
    } else {  // ardrone_autonomy's published front calibration (data/camera_info/ardrone_front.yaml)
      c.name = "driver_published";
      c.lens.K << 569.88, 0.0, 331.40, 0.0, 568.01, 135.88, 0.0, 0.0, 1.0;
      c.lens.D = {-0.5266, 0.2744, 0.0211, -0.0064, 0.0};
    }
    c.mount.base_to_camera_link.linear() = nominal_mount_.base_to_camera_link.linear() * RotationFromRpy(0.4 * kDeg, -0.5 * kDeg, 0.0);
    return c;
  }
  Arena arena_;
  CameraModel nominal_;
  CameraMount nominal_mount_;
};

TEST_P(Calibration, RecoversTheLensAndMountWithinTheirSigmas) {
  const Case c = Make(GetParam());
  const std::vector<View> views = Fly(arena_, c.lens, c.mount, 11 + GetParam());
  ASSERT_GT(views.size(), 100u);
  const CalibrationResult r = Calibrate(nominal_, nominal_mount_, Frames(views));
  EXPECT_EQ(r.frames_used, static_cast<int>(views.size()));
  EXPECT_TRUE(r.well_determined);
  for (const auto& e : r.parameters)
    std::printf("%s %-16s nominal %10.4f estimate %10.4f sigma %8.4f\n", c.name, e.name.c_str(), e.nominal, e.value, e.sigma);
  std::printf("%s: rms %.3f -> %.3f px over %d frames; chi2/dof %.2f\n", c.name, r.rms_before_px, r.rms_after_px,
              r.frames_used, r.variance_factor);
  for (const auto& w : r.weak) std::printf("%s: weak: %s\n", c.name, w.c_str());
  const double truth[] = {c.lens.K(0, 0), c.lens.K(1, 1), c.lens.K(0, 2), c.lens.K(1, 2)};
  for (int i = 0; i < 4; ++i) {
    const ParameterEstimate& e = r.parameters[i];
    EXPECT_NEAR(e.value, truth[i], 2.0) << c.name << " " << e.name;
    EXPECT_GT(e.sigma, 0.0) << e.name;
    EXPECT_LE(std::abs(e.value - truth[i]), 3.0 * e.sigma) << c.name << " " << e.name << " sigma " << e.sigma;
  }
  const double mount_truth[] = {0.4, -0.5};
  for (int i = 0; i < 2; ++i) {
    const ParameterEstimate& e = r.parameters[8 + i];
    EXPECT_LE(std::abs(e.value - mount_truth[i]), 3.0 * e.sigma) << c.name << " " << e.name << " sigma " << e.sigma;
  }
  // The residual is the detector's noise: within 1.2x its sigma; the nominal lens left far more.
  EXPECT_LE(r.rms_after_px, 1.2 * kNoisePx) << c.name;
  EXPECT_GT(r.rms_before_px, 3.0 * r.rms_after_px) << c.name;
  // PnP on a second flight: with the calibrated lens, within 1.1x the RMS it has with the true one.
  const std::vector<View> check = Fly(arena_, c.lens, c.mount, 101 + GetParam());
  const double with_truth = PnpRms(check, c.lens, c.mount);
  const double recalibrated = PnpRms(check, r.camera, c.mount);
  const double nominal = PnpRms(check, nominal_, c.mount);
  EXPECT_LE(recalibrated, 1.1 * with_truth) << c.name << ": " << recalibrated << " m vs " << with_truth << " m";
  EXPECT_GT(nominal, 1.5 * with_truth) << c.name;
  std::printf("%s: PnP RMS %.4f m true lens, %.4f m calibrated, %.4f m nominal\n", c.name, with_truth, recalibrated,
              nominal);
}

INSTANTIATE_TEST_SUITE_P(Lenses, Calibration, ::testing::Values(0, 1));

TEST(CalibrationInput, RefusesBadCornersAndTooFewFrames) {
  const CameraModel nominal = LoadCameraInfoYaml(DefaultCameraInfoPath());
  const CameraMount mount = LoadCameraMount(DefaultCameraMountPath());
  CalibrationFrame f;
  f.attitude_sigma = 0.01;
  for (int i = 0; i < 6; ++i) f.corners.push_back({Eigen::Vector3d(10, i, 1), Eigen::Vector2d(100, 100), 0.0});
  EXPECT_THROW(Calibrate(nominal, mount, {f}), std::invalid_argument);
  EXPECT_THROW(Calibrate(nominal, mount, {}), std::invalid_argument);
}

TEST(BodyAngles, InvertBodyRotation) {
  const Eigen::Vector3d a(0.1, -0.2, 2.5);
  EXPECT_TRUE(BodyAngles(BodyRotation(a[0], a[1], a[2])).isApprox(a, 1e-12));
}

}  // namespace
}  // namespace imav::calibrate
