// The distortion look-up: where output pixels sample the pinhole view, the GL projection's pixel
// conventions, and the remap's orientation and interpolation.
#include <gtest/gtest.h>

#include <random>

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

// A pinhole view of uniform random bytes for `map`.
std::vector<uint8_t> RandomPinhole(const DistortionMap& map, uint32_t seed) {
  std::vector<uint8_t> rgba(static_cast<size_t>(map.pinhole().width) * map.pinhole().height * 4);
  std::mt19937 random(seed);
  for (uint8_t& b : rgba) b = static_cast<uint8_t>(random() >> 24);
  return rgba;
}

// Every path this CPU runs gives the reference path's bytes: without noise, with noise, with noise
// strong enough to clamp, for seeds with high bits set; on the shared camera (a multiple of the
// SIMD width) and on an odd-sized one whose last pixels fall to the scalar tail.
TEST_F(DistortionMapTest, EveryRemapPathGivesTheScalarPathsBytes) {
  CameraModel odd = m_.camera;
  odd.width = 101, odd.height = 37;
  odd.K(0, 2) = 50.3, odd.K(1, 2) = 18.1;
  DistortionMap odd_map;
  std::string error;
  ASSERT_TRUE(DistortionMap::Build(odd, 1.0, &odd_map, &error)) << error;
  EXPECT_TRUE(DistortionMap::Supported(DistortionMap::BestPath()));
  int compared = 0;
  for (const DistortionMap* map : {&map_, &odd_map}) {
    const std::vector<uint8_t> pinhole = RandomPinhole(*map, 11);
    const size_t bytes = static_cast<size_t>(map->width()) * map->height() * 3;
    for (double sigma : {0.0, 2.0, 40.0}) {
      const SensorNoise noise(sigma);
      for (uint64_t seed : {uint64_t{1}, uint64_t{0xF123456789ABCDEFull}}) {
        // One byte past the image shows a path writing beyond it.
        std::vector<uint8_t> reference(bytes + 1, 0xA5);
        map->Apply(pinhole.data(), sigma > 0 ? &noise : nullptr, seed, reference.data(), RemapPath::kScalar);
        EXPECT_EQ(reference.back(), 0xA5);
        for (RemapPath path : {RemapPath::kSsse3, RemapPath::kAvx2}) {
          if (!DistortionMap::Supported(path)) continue;
          std::vector<uint8_t> out(bytes + 1, 0xA5);
          map->Apply(pinhole.data(), sigma > 0 ? &noise : nullptr, seed, out.data(), path);
          EXPECT_EQ(out, reference) << "path " << static_cast<int>(path) << " sigma " << sigma << " seed " << seed;
          ++compared;
        }
      }
    }
  }
  // The build machine runs at least the SSSE3 path (the build's baseline).
  EXPECT_GE(compared, 12);
}

// Through Apply (the fastest path) on a flat grey view: each channel's noise has zero mean and the
// requested variance, and is uncorrelated with the other channels and with the next pixel.
TEST_F(DistortionMapTest, NoiseIsIndependentBetweenChannelsAndPixels) {
  const PinholeView& p = map_.pinhole();
  std::vector<uint8_t> grey(static_cast<size_t>(p.width) * p.height * 4, 128);
  const SensorNoise noise(5.0);
  std::vector<uint8_t> rgb(static_cast<size_t>(map_.width()) * map_.height() * 3);
  map_.Apply(grey.data(), &noise, 2024, rgb.data());
  const size_t pixels = rgb.size() / 3;
  auto d = [&](size_t pixel, int c) { return double(rgb[3 * pixel + c]) - 128.0; };
  // Rounding to whole grey levels adds 1/12 level^2 of variance.
  const double variance = 25.0 + 1.0 / 12;
  const double n = static_cast<double>(pixels);
  for (int c = 0; c < 3; ++c) {
    double sum = 0, sum2 = 0, next = 0, other = 0;
    for (size_t i = 0; i < pixels; ++i) {
      sum += d(i, c), sum2 += d(i, c) * d(i, c), other += d(i, c) * d(i, (c + 1) % 3);
      if (i + 1 < pixels) next += d(i, c) * d(i + 1, c);
    }
    EXPECT_NEAR(sum / n, 0.0, 5 * std::sqrt(variance / n)) << c;
    EXPECT_NEAR(sum2 / n, variance, 5 * variance * std::sqrt(2.0 / n)) << c;
    // Correlations of independent samples: zero within 5 standard errors of 1/sqrt(n), the next
    // pixel's also within 5 of the pool's own lag-one correlation (SensorNoise), the other
    // channel's made zero in the pool.
    EXPECT_NEAR(next / n / variance, 0.0, 5 / std::sqrt(n) + 5 / std::sqrt(double(SensorNoise::kPoolPixels))) << c;
    EXPECT_NEAR(other / n / variance, 0.0, 5 / std::sqrt(n)) << c;
  }
}

// The samples of many runs: Gaussian with the requested sigma, channels and neighbours uncorrelated.
TEST(SensorNoiseTest, SeededGaussianWithTheRequestedSigma) {
  const SensorNoise noise(3.0);
  const size_t runs = 5000;  // 320000 pixels, about a frame and a half
  double sum = 0, sum2 = 0, sum4 = 0;
  // Fractions beyond 1, 2 and 3 sigma, and the lag-one products of each channel and between channels.
  const double thresholds[3] = {1.0, 2.0, 3.0};
  double beyond[3] = {0, 0, 0}, lag = 0, across = 0;
  double previous[3] = {0, 0, 0};
  for (size_t r = 0; r < runs; ++r) {
    const int32_t* run = noise.Run(42, r);
    for (size_t k = 0; k < SensorNoise::kRunPixels; ++k) {
      EXPECT_EQ(run[4 * k + 3], 0);
      double g[3];
      for (int c = 0; c < 3; ++c) {
        g[c] = std::ldexp(run[4 * k + c], -SensorNoise::kFracBits) / 3.0;  // in sigmas
        sum += g[c], sum2 += g[c] * g[c], sum4 += g[c] * g[c] * g[c] * g[c];
        for (int t = 0; t < 3; ++t) beyond[t] += std::abs(g[c]) > thresholds[t];
        lag += g[c] * previous[c];
      }
      across += g[0] * g[1] + g[1] * g[2];
      std::copy(g, g + 3, previous);
    }
  }
  const double pixels = double(runs * SensorNoise::kRunPixels), count = 3.0 * pixels;
  const double var = sum2 / count, kurtosis = sum4 / count / (var * var);
  // Sampling error: of the pool (3 * kPoolPixels draws) and of the reading (count samples).
  auto error = [&](double per_sample) {
    return 5 * (std::sqrt(per_sample / count) + std::sqrt(per_sample / (3.0 * SensorNoise::kPoolPixels)));
  };
  EXPECT_NEAR(sum / count, 0.0, error(1.0));
  EXPECT_NEAR(var, 1.0, error(2.0));
  EXPECT_NEAR(kurtosis, 3.0, error(24.0));  // a Gaussian's kurtosis is 3 (a uniform's 1.8), of variance 24 / n
  for (int t = 0; t < 3; ++t) {
    const double expected = std::erfc(thresholds[t] / std::sqrt(2.0));
    EXPECT_NEAR(beyond[t] / count, expected, error(expected * (1 - expected))) << thresholds[t];
  }
  EXPECT_NEAR(lag / count, 0.0, error(1.0));
  EXPECT_NEAR(across / (2.0 * pixels), 0.0, error(1.0));
}

// Runs start where their seed sends them, the same every time, evenly over the pool, and two pixels
// of a frame read the same pool sample as often as drawing with replacement would make them.
TEST(SensorNoiseTest, RunsAreSeededAndSpreadOverThePool) {
  const SensorNoise noise(2.0);
  EXPECT_EQ(noise.Run(7, 3), noise.Run(7, 3));
  EXPECT_NE(noise.Run(7, 3), noise.Run(8, 3));
  EXPECT_NE(noise.Run(7, 3), noise.Run(7, 4));
  // Sixteen bins of the pool: counts of 160000 runs' offsets within 5 sigma of even.
  constexpr int kBins = 16;
  const int runs = 160000;
  std::vector<int> bins(kBins, 0);
  for (int r = 0; r < runs; ++r) ++bins[SensorNoise::Offset(99, r) * kBins / SensorNoise::kPoolPixels];
  const double expected = double(runs) / kBins;
  for (int b = 0; b < kBins; ++b) EXPECT_NEAR(bins[b], expected, 5 * std::sqrt(expected)) << b;
  // A frame's 3600 runs: the pairs of pixels that read the same pool sample number
  // N^2 / 2 / kPoolPixels less those within a run (which never do). Two runs share
  // X = max(0, kRunPixels - |offset difference|) pixels, of variance about
  // (kRunPixels^2 + 2 sum j^2 for j < kRunPixels) / kPoolPixels, the run pairs independently.
  const double runs_per_frame = 3600, per_run = double(SensorNoise::kRunPixels), pool = double(SensorNoise::kPoolPixels);
  std::vector<int> uses(SensorNoise::kPoolPixels, 0);
  for (int r = 0; r < runs_per_frame; ++r) {
    for (size_t k = 0; k < SensorNoise::kRunPixels; ++k) ++uses[(SensorNoise::Offset(5, r) + k) % SensorNoise::kPoolPixels];
  }
  double shared = 0;
  for (const int u : uses) shared += double(u) * (u - 1) / 2;
  const double n = runs_per_frame * per_run;
  const double expected_shared = (n * n - runs_per_frame * per_run * per_run) / 2 / pool;
  const double x2 = (per_run * per_run + 2 * (per_run - 1) * per_run * (2 * per_run - 1) / 6) / pool;
  const double run_pairs = runs_per_frame * (runs_per_frame - 1) / 2;
  EXPECT_NEAR(shared, expected_shared, 5 * std::sqrt(run_pairs * x2));
}

}  // namespace
}  // namespace imav::sim
