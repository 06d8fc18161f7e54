// The distortion look-up: where output pixels sample the pinhole view, the GL projection's pixel
// conventions, and the remap's orientation and interpolation.
#include <gtest/gtest.h>

#include "imav_sim/render/distortion_map.h"
#include "imav_sim/render/sensor_noise.h"
#include "render_test_util.h"

namespace imav::sim {
namespace {

class DistortionMapTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string error;
    ASSERT_TRUE(DistortionMap::Build(m_.camera, 1.0, &map_, &error)) << error;
  }
  test::Models m_;
  DistortionMap map_;
};

TEST_F(DistortionMapTest, OutputPixelsSampleWhereTheirRaysHitThePinholeView) {
  const PinholeView& p = map_.pinhole();
  EXPECT_EQ(p.fx, m_.camera.K(0, 0));
  EXPECT_EQ(p.fy, m_.camera.K(1, 1));
  for (int v = 0; v < m_.camera.height; v += 17) {
    for (int u = 0; u < m_.camera.width; u += 23) {
      Eigen::Vector2d n;
      ASSERT_TRUE(m_.camera.Undistort(m_.camera.PixelToNormalised({u, v}), &n));
      const Eigen::Vector2d expected(p.fx * n.x() + p.cx, p.fy * n.y() + p.cy);
      // Weights in 1/64 of a pixel: within half of that.
      const double step = 1.0 / (1 << DistortionMap::kWeightBits);
      EXPECT_NEAR(map_.Source(u, v).x(), expected.x(), 0.5 * step + 1e-9);
      EXPECT_NEAR(map_.Source(u, v).y(), expected.y(), 0.5 * step + 1e-9);
      // Every bilinear tap is inside the view.
      EXPECT_GE(expected.minCoeff(), 0.0);
      EXPECT_LT(expected.x() + 1, p.width);
      EXPECT_LT(expected.y() + 1, p.height);
    }
  }
  // Barrel distortion: the image's corners see wider than the pinhole would.
  EXPECT_LT(map_.Source(0, 0).x(), p.cx - p.fx * (m_.camera.K(0, 2) / m_.camera.K(0, 0)) - 10);
}

TEST_F(DistortionMapTest, ClipMatrixPutsPixelCentresAtHalfIntegersWithRowsBottomUp) {
  const PinholeView& p = map_.pinhole();
  const Eigen::Matrix4d clip = OpticalToClip(p, 0.02);
  for (const Eigen::Vector3d& x : {Eigen::Vector3d(0.3, -0.2, 4.0), Eigen::Vector3d(-1.0, 0.5, 2.0)}) {
    const Eigen::Vector4d c = clip * x.homogeneous();
    const double window_x = (c.x() / c.w() + 1) * p.width / 2, window_y = (c.y() / c.w() + 1) * p.height / 2;
    const double u = p.fx * x.x() / x.z() + p.cx, v = p.fy * x.y() / x.z() + p.cy;
    EXPECT_NEAR(window_x, u + 0.5, 1e-9);
    EXPECT_NEAR(window_y, p.height - 0.5 - v, 1e-9);
    EXPECT_NEAR(c.z() / c.w(), 0.02 / x.z(), 1e-12);  // reversed depth
  }
}

TEST_F(DistortionMapTest, RemapInterpolatesBilinearlyFromBottomUpRows) {
  const PinholeView& p = map_.pinhole();
  // A texture whose red is the column and green the row (top-down, modulo 256) of each texel.
  std::vector<uint8_t> rgba(static_cast<size_t>(p.width) * p.height * 4);
  for (int row_gl = 0; row_gl < p.height; ++row_gl) {
    for (int u = 0; u < p.width; ++u) {
      uint8_t* t = &rgba[(static_cast<size_t>(row_gl) * p.width + u) * 4];
      t[0] = static_cast<uint8_t>(u % 256);
      t[1] = static_cast<uint8_t>((p.height - 1 - row_gl) % 256);
      t[2] = 77;
      t[3] = 255;
    }
  }
  std::vector<uint8_t> rgb(static_cast<size_t>(map_.width()) * map_.height() * 3);
  map_.Apply(rgba.data(), nullptr, 0, rgb.data());
  int checked = 0;
  for (int v = 0; v < map_.height(); ++v) {
    for (int u = 0; u < map_.width(); ++u) {
      const Eigen::Vector2d s = map_.Source(u, v);
      const uint8_t* out = &rgb[3 * (static_cast<size_t>(v) * map_.width() + u)];
      EXPECT_EQ(out[2], 77);
      if (int(s.x()) % 256 == 255 || int(s.y()) % 256 == 255) continue;  // the ramp wraps there
      ASSERT_NEAR(out[0], std::fmod(s.x(), 256.0), 0.5 + 1e-9) << u << " " << v;
      ASSERT_NEAR(out[1], std::fmod(s.y(), 256.0), 0.5 + 1e-9) << u << " " << v;
      ++checked;
    }
  }
  EXPECT_GT(checked, map_.width() * map_.height() * 9 / 10);
}

TEST(SensorNoiseTest, SeededGaussianWithTheRequestedSigma) {
  const SensorNoise noise(3.0);
  SensorNoise::Stream stream = noise.Start(42);
  const int n = 300000;
  double sum = 0, sum2 = 0, sum4 = 0;
  std::vector<int32_t> first;
  for (int i = 0; i < n; ++i) {
    int32_t s[4];
    stream.NextTriple(s);
    for (int32_t x : {s[0], s[1], s[2]}) {
      const double g = std::ldexp(x, -SensorNoise::kFracBits);
      sum += g, sum2 += g * g, sum4 += g * g * g * g;
      if (first.size() < 30) first.push_back(x);
    }
  }
  const double count = 3.0 * n, var = sum2 / count, kurtosis = sum4 / count / (var * var);
  EXPECT_NEAR(sum / count, 0.0, 5 * 3.0 / std::sqrt(count));
  EXPECT_NEAR(var, 9.0, 5 * 9.0 * std::sqrt(2.0 / count));
  // A Gaussian's kurtosis is 3 (a uniform's 1.8); the 3.7-sigma tail cut lowers it a little.
  EXPECT_NEAR(kurtosis, 3.0, 0.1);
  SensorNoise::Stream again = noise.Start(42);
  for (size_t i = 0; i < first.size(); i += 3) {
    int32_t s[4];
    again.NextTriple(s);
    EXPECT_EQ(s[0], first[i]);
  }
}

}  // namespace
}  // namespace imav::sim
