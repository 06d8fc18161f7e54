// The same seed and command script repeat a flight bit for bit, images included; another seed
// does not.
#include <gtest/gtest.h>

#include <cstring>

#include "sim_fixture.h"

namespace imav::sim {
namespace {

// FNV-1a over bytes.
uint64_t Hash(const void* data, size_t n, uint64_t h = 1469598103934665603ull) {
  const auto* p = static_cast<const uint8_t*>(data);
  for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  return h;
}

constexpr int kPeriods = 40;  // 1.3 s of flight, 40 images

struct Trace {
  std::vector<double> values;   // poses, IMU, navdata, sonar, corners, in order
  std::vector<uint64_t> images; // hash per frame
  bool rendered_any = false;
};

// A scripted flight (take-off, a command, landing while still climbing), every output recorded.
Trace Fly(uint64_t seed, bool render) {
  SimulatorConfig c;
  c.seed = seed;
  std::unique_ptr<Renderer> renderer;
  if (render) {
    std::string error;
    renderer = MakeOsMesaRenderer(test::SharedWorld().arena, test::SharedWorld().camera, &error);
    EXPECT_TRUE(renderer) << error;
  }
  auto sim = test::MakeSim(c, std::move(renderer));
  Trace trace;
  PeriodOutput out;
  for (int period = 0; period < kPeriods; ++period) {
    if (period == 1) sim->Takeoff();
    if (period == 20) sim->SetCommand(test::Command(0.6, 0.1, 0.2, 0.3));  // ignored while taking off
    if (period == 30) sim->Land();
    sim->RunPeriod(&out);
    for (const auto& g : out.ground_truth) {
      for (int i = 0; i < 3; ++i) trace.values.push_back(g.state.position[i]);
      trace.values.push_back(g.state.orientation.w());
    }
    for (const auto& s : out.imu) {
      for (int i = 0; i < 3; ++i) trace.values.push_back(s.linear_acceleration[i] + s.angular_velocity[i]);
    }
    for (const auto& s : out.navdata) trace.values.push_back(s.velocity_body.x() + s.rpy.z());
    for (const auto& s : out.sonar) trace.values.push_back(s.range);
    if (out.has_frame) {
      for (const auto& lm : out.frame.corners) trace.values.push_back(lm.raw[0].x());
      if (out.frame.rendered) {
        trace.rendered_any = true;
        trace.images.push_back(Hash(out.frame.rgb.data(), out.frame.rgb.size()));
      }
    }
  }
  return trace;
}

TEST(Determinism, SameSeedSameFlightBitForBit) {
  const Trace a = Fly(7, true), b = Fly(7, true);
  ASSERT_EQ(a.values.size(), b.values.size());
  EXPECT_EQ(0, std::memcmp(a.values.data(), b.values.data(), a.values.size() * sizeof(double)));
  EXPECT_TRUE(a.rendered_any);
  EXPECT_EQ(a.images.size(), static_cast<size_t>(kPeriods));
  EXPECT_EQ(a.images, b.images);
}

TEST(Determinism, AnotherSeedDiffers) {
  const Trace a = Fly(7, true), b = Fly(8, true);
  ASSERT_EQ(a.values.size(), b.values.size());
  EXPECT_NE(0, std::memcmp(a.values.data(), b.values.data(), a.values.size() * sizeof(double)));
  EXPECT_NE(a.images, b.images);  // sensor noise of the images is seeded too
}

}  // namespace
}  // namespace imav::sim
