#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "imav_common/camera_model.h"
#include "imav_common/config_paths.h"

namespace imav {
namespace {

TEST(CameraModel, ShippedCalibrationLoads) {
  const CameraModel cam = LoadCameraInfoYaml(DefaultCameraInfoPath());
  EXPECT_EQ(cam.width, 640);
  EXPECT_EQ(cam.height, 360);
  EXPECT_DOUBLE_EQ(cam.K(0, 0), 564.45);
  EXPECT_DOUBLE_EQ(cam.D[0], -0.5144);
}

TEST(CameraModel, ProjectsAKnownPoint) {
  const CameraModel cam = LoadCameraInfoYaml(DefaultCameraInfoPath());
  Eigen::Vector2d px;
  // On the optical axis distortion does nothing: the principal point.
  ASSERT_TRUE(cam.Project({0.0, 0.0, 5.0}, &px));
  EXPECT_NEAR(px.x(), 324.24, 1e-12);
  EXPECT_NEAR(px.y(), 194.37, 1e-12);
  // Off axis, by hand: x = 0.2, y = -0.1, r2 = 0.05.
  ASSERT_TRUE(cam.Project({1.0, -0.5, 5.0}, &px));
  const double x = 0.2, y = -0.1, r2 = 0.05;
  const double radial = 1 - 0.5144 * r2 + 0.2767 * r2 * r2;
  const double xd = x * radial + 2 * 0.0047 * x * y + 0.0002 * (r2 + 2 * x * x);
  const double yd = y * radial + 0.0047 * (r2 + 2 * y * y) + 2 * 0.0002 * x * y;
  EXPECT_NEAR(px.x(), 564.45 * xd + 324.24, 1e-9);
  EXPECT_NEAR(px.y(), 562.40 * yd + 194.37, 1e-9);
  EXPECT_FALSE(cam.Project({0.0, 0.0, -1.0}, &px));
}

TEST(CameraModel, DistortionRoundTripsToAMicroPixel) {
  const CameraModel cam = LoadCameraInfoYaml(DefaultCameraInfoPath());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.5, cam.width - 0.5), v(-0.5, cam.height - 0.5);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector2d raw(u(rng), v(rng));
    Eigen::Vector2d ideal;
    ASSERT_TRUE(cam.UndistortPixel(raw, &ideal)) << raw.transpose();
    EXPECT_LT((cam.DistortPixel(ideal) - raw).norm(), 1e-6) << raw.transpose();
  }
}

TEST(CameraModel, DistortJacobianMatchesFiniteDifferences) {
  // Central differences, step 1e-6 on normalised coordinates of size <= 0.7 (the image's corners):
  // truncation ~h^2 |d3 Distort| ~ 1e-11, rounding ~eps / h ~ 2e-10.
  const CameraModel cam = LoadCameraInfoYaml(DefaultCameraInfoPath());
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-0.6, 0.6), v(-0.35, 0.35);
  const double h = 1e-6;
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector2d n(u(rng), v(rng));
    Eigen::Matrix2d numeric;
    for (int k = 0; k < 2; ++k) {
      const Eigen::Vector2d d = h * Eigen::Vector2d::Unit(k);
      numeric.col(k) = (cam.Distort(n + d) - cam.Distort(n - d)) / (2.0 * h);
    }
    EXPECT_LT((numeric - cam.DistortJacobian(n)).cwiseAbs().maxCoeff(), 1e-9) << n.transpose();
  }
}

TEST(CameraModel, ProjectWithJacobianIsProjectAndItsDerivative) {
  // Points 1 to 10 m ahead inside the field of view. The pixel differs from Project's by the
  // rounding of x * (1 / z) against x / z: an ulp of n, times f ~ 560 px, ~1e-13 px. The
  // Jacobian (entries f / z <= 560 px/m) against central differences with step 1e-6 m: rounding
  // ~eps |px| / h ~ 1.5e-7 px/m dominates.
  const CameraModel cam = LoadCameraInfoYaml(DefaultCameraInfoPath());
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> depth(1.0, 10.0), u(-0.5, 0.5), v(-0.3, 0.3);
  const double h = 1e-6;
  for (int i = 0; i < 500; ++i) {
    const double z = depth(rng);
    const Eigen::Vector3d p(u(rng) * z, v(rng) * z, z);
    Eigen::Vector2d px, px_plain;
    Eigen::Matrix<double, 2, 3> J;
    ASSERT_TRUE(cam.ProjectWithJacobian(p, &px, &J));
    ASSERT_TRUE(cam.Project(p, &px_plain));
    EXPECT_LT((px - px_plain).norm(), 1e-12);
    Eigen::Matrix<double, 2, 3> numeric;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d d = h * Eigen::Vector3d::Unit(k);
      Eigen::Vector2d plus, minus;
      ASSERT_TRUE(cam.ProjectWithJacobian(p + d, &plus));
      ASSERT_TRUE(cam.ProjectWithJacobian(p - d, &minus));
      numeric.col(k) = (plus - minus) / (2.0 * h);
    }
    EXPECT_LT((numeric - J).cwiseAbs().maxCoeff(), 1e-6) << p.transpose();
  }
  Eigen::Vector2d px;
  EXPECT_FALSE(cam.ProjectWithJacobian({0.0, 0.0, 0.0}, &px));
  EXPECT_FALSE(cam.ProjectWithJacobian({0.0, 0.0, std::nan("")}, &px));
}

TEST(CameraModel, RefusesBadCalibration) {
  EXPECT_THROW(ParseCameraInfoYaml("image_width: 640"), CameraError);
  EXPECT_THROW(ParseCameraInfoYaml("not: [valid"), CameraError);
  const std::string bad_model =
      "image_width: 640\nimage_height: 360\ncamera_matrix: {data: [1,0,0,0,1,0,0,0,1]}\n"
      "distortion_model: equidistant\ndistortion_coefficients: {data: [0,0,0,0,0]}\n";
  try {
    ParseCameraInfoYaml(bad_model);
    ADD_FAILURE() << "accepted an unsupported distortion model";
  } catch (const CameraError& e) {
    EXPECT_NE(std::string(e.what()).find("distortion_model"), std::string::npos);
  }
  EXPECT_THROW(LoadCameraInfoYaml("/nonexistent.yaml"), CameraError);
}

TEST(CameraMount, OpticalFrameLooksAlongTheBodyXAxis) {
  const CameraMount mount = LoadCameraMount(DefaultCameraMountPath());
  const Eigen::Isometry3d base_to_optical = mount.BaseToOptical();
  // Optical z is body x, optical x is body -y (right), optical y is body -z (down).
  EXPECT_TRUE((base_to_optical.linear() * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitX()));
  EXPECT_TRUE((base_to_optical.linear() * Eigen::Vector3d::UnitX()).isApprox(-Eigen::Vector3d::UnitY()));
  EXPECT_TRUE((base_to_optical.linear() * Eigen::Vector3d::UnitY()).isApprox(-Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE(base_to_optical.translation().isApprox(Eigen::Vector3d(0.21, 0.0, 0.0)));
}

TEST(CameraInfoYaml, WritesWhatTheParserReadsBackExactly) {
  CameraModel c = LoadCameraInfoYaml(DefaultCameraInfoPath());
  c.K(0, 2) = 331.25 + 1e-9;
  c.D[0] = -0.5266;
  const CameraModel back = ParseCameraInfoYaml(CameraInfoYaml(c));
  EXPECT_EQ(back.width, c.width);
  EXPECT_EQ(back.height, c.height);
  EXPECT_EQ(back.name, c.name);
  EXPECT_EQ(back.K, c.K);
  EXPECT_EQ(back.D, c.D);
}

}  // namespace
}  // namespace imav
