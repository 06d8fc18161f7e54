// The distortion look-up: where output pixels sample the pinhole view, the GL projection's pixel
// conventions, and the remap's orientation and interpolation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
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
// strong enough to clamp (up to the largest sigma), for seeds with high bits set; on the shared
// camera and on an odd-sized one whose last pixels fall to the paths' scalar tails.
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
    for (double sigma : {0.0, 2.0, 0.37, 40.0, SensorNoise::kMaxSigma}) {
      const SensorNoise noise(sigma);
      for (uint64_t seed : {uint64_t{1}, uint64_t{0xF123456789ABCDEFull}}) {
        // One byte past the image shows a path writing beyond it.
        std::vector<uint8_t> reference(bytes + 1, 0xA5);
        map->Apply(pinhole.data(), sigma > 0 ? &noise : nullptr, seed, reference.data(), RemapPath::kScalar);
        EXPECT_EQ(reference.back(), 0xA5);
        for (RemapPath path : {RemapPath::kSsse3, RemapPath::kAvx2, RemapPath::kAvx512}) {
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
  EXPECT_GE(compared, 20);
}

// Through Apply (the fastest path) on a flat grey view, so that each output is 128 plus the noise
// rounded half up: every channel's histogram matches the rounded Gaussian's probabilities
// (chi-square), and the noise is uncorrelated between channels, with the next pixel, with the next
// ARS block's pixels, with the pixel below, and with the next frame's.
TEST_F(DistortionMapTest, NoiseIsIndependentBetweenChannelsAndPixels) {
  const PinholeView& p = map_.pinhole();
  std::vector<uint8_t> grey(static_cast<size_t>(p.width) * p.height * 4, 128);
  const double sigma = 5.0;
  const SensorNoise noise(sigma);
  std::vector<uint8_t> rgb(static_cast<size_t>(map_.width()) * map_.height() * 3), next_frame(rgb.size());
  map_.Apply(grey.data(), &noise, 2024, rgb.data());
  map_.Apply(grey.data(), &noise, 2025, next_frame.data());
  const size_t pixels = rgb.size() / 3, width = static_cast<size_t>(map_.width());
  auto d = [&](const std::vector<uint8_t>& image, size_t pixel, int c) { return double(image[3 * pixel + c]) - 128.0; };
  // Rounding to whole grey levels adds 1/12 level^2 of variance.
  const double variance = sigma * sigma + 1.0 / 12;
  const double n = static_cast<double>(pixels);
  constexpr int kBins = 16;  // |k| < kBins one bin each, the two tails beyond pooled
  auto cdf = [&](double x) { return 0.5 * std::erfc(-x / (sigma * std::sqrt(2.0))); };
  for (int c = 0; c < 3; ++c) {
    double sum = 0, sum2 = 0;
    double products[5] = {0, 0, 0, 0, 0};  // next pixel, other channel, 8 pixels on, pixel below, next frame
    std::vector<double> histogram(2 * kBins + 1, 0.0);
    for (size_t i = 0; i < pixels; ++i) {
      const double x = d(rgb, i, c);
      sum += x, sum2 += x * x;
      products[1] += x * d(rgb, i, (c + 1) % 3);
      products[4] += x * d(next_frame, i, c);
      if (i + 1 < pixels) products[0] += x * d(rgb, i + 1, c);
      if (i + 8 < pixels) products[2] += x * d(rgb, i + 8, c);
      if (i + width < pixels) products[3] += x * d(rgb, i + width, c);
      histogram[static_cast<size_t>(std::clamp(static_cast<int>(x), -kBins, kBins) + kBins)] += 1;
    }
    EXPECT_NEAR(sum / n, 0.0, 5 * std::sqrt(variance / n)) << c;
    EXPECT_NEAR(sum2 / n, variance, 5 * variance * std::sqrt(2.0 / n)) << c;
    // Correlations of independent samples: zero within 5 standard errors of 1/sqrt(n).
    for (int k = 0; k < 5; ++k) EXPECT_NEAR(products[k] / n / variance, 0.0, 5 / std::sqrt(n)) << c << " " << k;
    double chi2 = 0;
    for (int k = -kBins; k <= kBins; ++k) {
      const double lo = k == -kBins ? 0.0 : cdf(k - 0.5), hi = k == kBins ? 1.0 : cdf(k + 0.5);
      const double expected = n * (hi - lo);
      const double observed = histogram[static_cast<size_t>(k + kBins)];
      chi2 += (observed - expected) * (observed - expected) / expected;
    }
    // Chi-square with 2 kBins degrees of freedom: mean 2 kBins, variance 4 kBins; 6 of its sigmas.
    // (A uniform or a sum-of-quantiles generator of the same variance lands in the thousands.)
    const double dof = 2 * kBins;
    EXPECT_LT(chi2, dof + 6 * std::sqrt(2 * dof)) << c;
  }
}

// The reference draw: zero mean, the variance, a Gaussian's kurtosis and tail fractions, no lag or
// cross-channel correlation; the same seed repeats, a stream can start anywhere, and other seeds
// give other, uncorrelated samples.
TEST(SensorNoiseTest, SeededGaussianWithTheRequestedSigma) {
  const double sigma = 3.0;
  const SensorNoise noise(sigma);
  const size_t n = 900000;
  std::vector<int32_t> samples(n), other(n);
  noise.Draw(42, 0, n, samples.data());
  noise.Draw(43, 0, n, other.data());
  auto g = [&](const std::vector<int32_t>& s, size_t i) { return std::ldexp(s[i], -SensorNoise::kFracBits) / sigma; };
  double sum = 0, sum2 = 0, sum4 = 0, lag = 0, across = 0, seeds = 0;
  const double thresholds[3] = {1.0, 2.0, 3.0};
  double beyond[3] = {0, 0, 0};
  for (size_t i = 0; i < n; ++i) {
    const double x = g(samples, i);
    sum += x, sum2 += x * x, sum4 += x * x * x * x;
    for (int k = 0; k < 3; ++k) beyond[k] += std::abs(x) > thresholds[k];
    if (i + 3 < n) lag += x * g(samples, i + 3);  // the same channel of the next pixel
    if (i % 3 != 2) across += x * g(samples, i + 1);
    seeds += x * g(other, i);
  }
  const double count = static_cast<double>(n), var = sum2 / count, kurtosis = sum4 / count / (var * var);
  EXPECT_NEAR(sum / count, 0.0, 5 / std::sqrt(count));
  EXPECT_NEAR(var, 1.0, 5 * std::sqrt(2.0 / count));
  // A Gaussian's kurtosis is 3 with a standard error of sqrt(24 / n) (a uniform's is 1.8; the tail
  // cut at 3.97 sigma lowers it by 0.0023).
  EXPECT_NEAR(kurtosis, 3.0, 5 * std::sqrt(24.0 / count) + 0.003);
  // Two-sided Gaussian tail fractions, within 5 standard errors plus the shape's 2 x 1.6e-4.
  for (int k = 0; k < 3; ++k) {
    const double expected = std::erfc(thresholds[k] / std::sqrt(2.0));
    EXPECT_NEAR(beyond[k] / count, expected, 5 * std::sqrt(expected * (1 - expected) / count) + 3.2e-4)
        << thresholds[k];
  }
  EXPECT_NEAR(lag / count, 0.0, 5 / std::sqrt(count));
  EXPECT_NEAR(across / (2.0 * count / 3), 0.0, 5 / std::sqrt(2.0 * count / 3));
  EXPECT_NEAR(seeds / count, 0.0, 5 / std::sqrt(count));
  EXPECT_NE(samples, other);
  // The same seed repeats; a draw from sample 1001 on (mid-block) is the same stream's slice.
  std::vector<int32_t> again(n), slice(77);
  noise.Draw(42, 0, n, again.data());
  EXPECT_EQ(again, samples);
  noise.Draw(42, 1001, slice.size(), slice.data());
  EXPECT_TRUE(std::equal(slice.begin(), slice.end(), samples.begin() + 1001));
}

// All 65536 levels of one sigma together: the mean exactly zero, the variance sigma^2, the shape
// within the header's Kolmogorov distance of the normal CDF, the tails out to 3.97 sigma; from
// below a grey level to the largest sigma. Sigma zero gives zeros.
TEST(SensorNoiseTest, LevelsHaveZeroMeanTheVarianceAndTheNormalShape) {
  for (double sigma : {0.2, 0.9, 2.0, 3.3, 17.0, 40.0, SensorNoise::kMaxSigma}) {
    const SensorNoise noise(sigma);
    std::vector<double> levels(65536);
    int64_t sum = 0;
    double sum2 = 0;
    for (int w = 0; w < 65536; ++w) {
      const int32_t s = noise.Sample(static_cast<uint16_t>(w));
      EXPECT_EQ(s, static_cast<int32_t>(noise.Signed(static_cast<uint16_t>(w))) * (1 << noise.shift()));
      sum += s;
      levels[w] = std::ldexp(s, -SensorNoise::kFracBits) / sigma;  // in sigmas
      sum2 += levels[w] * levels[w];
    }
    EXPECT_EQ(sum, 0) << sigma;
    // To 1e-4 while sigma spans thousands of fixed-point units (1/4096 grey level), less below.
    EXPECT_NEAR(sum2 / 65536, 1.0, sigma >= 0.5 ? 1e-4 : 5e-4) << sigma;
    std::sort(levels.begin(), levels.end());
    double distance = 0;
    for (size_t i = 0; i < levels.size(); ++i) {
      const double phi = 0.5 * std::erfc(-levels[i] / std::sqrt(2.0));
      distance = std::max({distance, std::abs(phi - i / 65536.0), std::abs(phi - (i + 1) / 65536.0)});
    }
    // 4096 quantiles would be 1.2e-4 away at best (1.95e-4 with the old table's rounding). The fixed
    // point is 1/4096 grey level: below a grey level its steps (and the coefficients' rounding to
    // them, up to 1.5 steps) widen the distance.
    EXPECT_LT(distance, sigma >= 1 ? 1.7e-4 : 1.7e-4 + 0.4 * 1.5 / (sigma * 4096)) << sigma;
    EXPECT_GT(levels.back(), 3.9) << sigma;
    EXPECT_LT(levels.back(), 4.1) << sigma;
    EXPECT_EQ(levels.front(), -levels.back()) << sigma;
  }
  const SensorNoise none(0.0);
  std::vector<int32_t> zeros(100, 1);
  none.Draw(7, 0, zeros.size(), zeros.data());
  EXPECT_EQ(zeros, std::vector<int32_t>(100, 0));
}

}  // namespace
}  // namespace imav::sim
