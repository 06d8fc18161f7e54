// The link between the simulated drone and the stack (sensor_link.h): latencies, stamps, order,
// losses, freezes and the injected faults, on synthetic periods at the simulator's rates.
#include "imav_sim/sensor_link.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

namespace imav::sim {
namespace {

constexpr double kPeriod = 1.0 / 30.0;

// Period k of a simulator at 30 Hz camera, 200 Hz IMU, 50 Hz navdata, 25 Hz sonar; the frame's
// image is one byte holding k (so that it can be recognised), stamped mid-period.
PeriodOutput Period(int k) {
  PeriodOutput p;
  const double start = k * kPeriod, end = (k + 1) * kPeriod;
  p.end = end;
  for (int i = static_cast<int>(std::ceil(start * 200 + 1e-9)); i / 200.0 <= end + 1e-12; ++i) {
    ImuSample s;
    s.stamp = i / 200.0;
    s.angular_velocity = Eigen::Vector3d(0.01, 0.02, 0.03);
    s.linear_acceleration = Eigen::Vector3d(0.0, 0.0, 9.81);
    p.imu.push_back(s);
  }
  for (int i = static_cast<int>(std::ceil(start * 50 + 1e-9)); i / 50.0 <= end + 1e-12; ++i) {
    NavdataSample s;
    s.stamp = i / 50.0;
    p.navdata.push_back(s);
  }
  for (int i = static_cast<int>(std::ceil(start * 25 + 1e-9)); i / 25.0 <= end + 1e-12; ++i) {
    SonarSample s;
    s.stamp = i / 25.0;
    s.range = 1.0;
    p.sonar.push_back(s);
  }
  p.has_frame = true;
  p.frame.stamp = end - kPeriod / 2;
  p.frame.index = static_cast<uint64_t>(k + 1);
  p.frame.rendered = true;
  p.frame.rgb = {static_cast<uint8_t>(k % 256)};
  return p;
}

// Every delivery of `periods` periods, period by period.
std::vector<Delivery> RunLink(SensorLink* link, int periods) {
  std::vector<Delivery> out(periods);
  for (int k = 0; k < periods; ++k) {
    PeriodOutput p = Period(k);
    link->Push(&p);
    link->Deliver(p.end, &out[k]);
  }
  return out;
}

TEST(SensorLink, WithNothingSetEverythingArrivesAtOnceUnchanged) {
  SensorLink link(LinkParams{}, FaultParams{}, 1);
  EXPECT_TRUE(link.Transparent());
  for (int k = 0; k < 60; ++k) {
    PeriodOutput p = Period(k);
    const PeriodOutput copy = Period(k);
    link.Push(&p);
    Delivery d;
    link.Deliver(p.end, &d);
    ASSERT_EQ(d.imu.size(), copy.imu.size());
    for (size_t i = 0; i < d.imu.size(); ++i) {
      EXPECT_EQ(d.imu[i].stamp, copy.imu[i].stamp);
      EXPECT_EQ(d.imu[i].arrival, copy.imu[i].stamp);
      EXPECT_EQ(d.imu[i].sample.angular_velocity, copy.imu[i].angular_velocity);
    }
    EXPECT_EQ(d.navdata.size(), copy.navdata.size());
    EXPECT_EQ(d.sonar.size(), copy.sonar.size());
    ASSERT_EQ(d.frames.size(), 1u);
    EXPECT_EQ(d.frames[0].stamp, copy.frame.stamp);
    EXPECT_EQ(d.frames[0].frame.rgb, copy.frame.rgb);
    EXPECT_EQ(d.frames[0].corruption, Corruption::kNone);
    EXPECT_TRUE(d.notices.empty());
  }
}

TEST(SensorLink, LateInOrderAndStampedOnArrival) {
  for (const bool on_arrival : {true, false}) {
    LinkParams l;
    l.stamp_on_arrival = on_arrival;
    l.navdata = {0.025, 0.015};
    l.video = {0.075, 0.05};
    SensorLink link(l, FaultParams{}, 7);
    EXPECT_FALSE(link.Transparent());
    double last_imu = -1, last_frame = -1;
    int frames = 0;
    std::map<double, double> imu_arrival;  // moment -> arrival
    for (int k = 0; k < 300; ++k) {
      PeriodOutput p = Period(k);
      link.Push(&p);
      Delivery d;
      link.Deliver(p.end, &d);
      for (const auto& a : d.imu) {
        const double moment = a.sample.stamp;
        EXPECT_GE(a.arrival, moment + 0.025 - 1e-12);
        EXPECT_LE(a.arrival, p.end);
        EXPECT_GE(a.arrival, last_imu);  // in order
        last_imu = a.arrival;
        EXPECT_EQ(a.stamp, on_arrival ? a.arrival : moment);
        imu_arrival[moment] = a.arrival;
      }
      // Navdata of an instant comes in the same packet as that instant's IMU sample.
      for (const auto& a : d.navdata) {
        if (imu_arrival.count(a.sample.stamp)) {
          EXPECT_EQ(a.arrival, imu_arrival[a.sample.stamp]);
        }
      }
      for (const auto& f : d.frames) {
        EXPECT_GE(f.arrival, f.frame.stamp + 0.075 - 1e-12);
        EXPECT_GT(f.arrival, last_frame);  // no two frames share a stamp
        last_frame = f.arrival;
        EXPECT_EQ(f.stamp, on_arrival ? f.arrival : f.frame.stamp);
        EXPECT_EQ(f.frame.rgb[0], static_cast<uint8_t>((f.frame.index - 1) % 256));
        ++frames;
      }
    }
    // Nothing lost: all but the frames still on their way at the end (at most 0.125 s of them).
    EXPECT_GE(frames, 300 - 4);
  }
}

TEST(SensorLink, FramesLostAtTheirRate) {
  LinkParams l;
  l.frame_drop_rate = 0.1;
  SensorLink link(l, FaultParams{}, 3);
  int delivered = 0;
  const int n = 3000;
  for (const Delivery& d : RunLink(&link, n)) delivered += static_cast<int>(d.frames.size());
  const double lost = n - delivered, expected = 0.1 * n, sigma = std::sqrt(n * 0.1 * 0.9);
  EXPECT_NEAR(lost, expected, 4 * sigma);
}

TEST(SensorLink, RandomFreezesOfTheirLengths) {
  LinkParams l;
  l.freeze_rate = 0.2;
  l.freeze_min = 0.1;
  l.freeze_max = 2.0;
  SensorLink link(l, FaultParams{}, 11);
  const std::vector<Delivery> all = RunLink(&link, 30 * 300);  // 300 s
  std::vector<double> stamps;
  int freezes = 0;
  for (const Delivery& d : all) {
    for (const auto& f : d.frames) stamps.push_back(f.frame.stamp);
    for (const std::string& n : d.notices) freezes += n.find("video freeze") != std::string::npos;
  }
  // Poisson: 60 expected in 300 s (less the time spent frozen, at most a few percent here).
  EXPECT_NEAR(freezes, 0.2 * 300, 4 * std::sqrt(0.2 * 300));
  int gaps = 0;
  for (size_t i = 1; i < stamps.size(); ++i) {
    const double gap = stamps[i] - stamps[i - 1];
    if (gap > 1.5 * kPeriod) {
      ++gaps;
      EXPECT_GE(gap, 0.1 - kPeriod);
      EXPECT_LE(gap, 2.0 + 2 * kPeriod);
    }
  }
  EXPECT_GE(gaps, freezes * 0.8);  // the shortest freezes may be shorter than one frame apart
}

TEST(SensorLink, InjectedFaultsActWhereAndWhenTheySay) {
  FaultParams f;
  f.camera_freeze_at = 2.0;
  f.camera_freeze_s = 0.5;
  f.navdata_dropout_at = 4.0;
  f.navdata_dropout_s = 1.0;
  f.imu_stamp_glitch_at = 6.0;
  f.imu_stamp_glitch = 0.5;
  f.corrupt_images_at = 8.0;
  f.corrupt_images = 4;
  SensorLink link(LinkParams{}, f, 5);
  int glitched = 0, corrupt = 0;
  std::vector<Corruption> kinds;
  for (const Delivery& d : RunLink(&link, 30 * 10)) {
    for (const auto& fr : d.frames) {
      EXPECT_FALSE(fr.frame.stamp >= 2.0 && fr.frame.stamp < 2.5) << fr.frame.stamp;
      if (fr.corruption != Corruption::kNone) {
        EXPECT_GE(fr.frame.stamp, 8.0);
        kinds.push_back(fr.corruption);
        ++corrupt;
      }
    }
    for (const auto& a : d.imu) {
      EXPECT_FALSE(a.sample.stamp >= 4.0 && a.sample.stamp < 5.0);
      if (a.stamp != a.sample.stamp) {
        EXPECT_NEAR(a.stamp - a.sample.stamp, 0.5, 1e-12);
        EXPECT_GE(a.sample.stamp, 6.0);
        ++glitched;
      }
    }
    for (const auto& a : d.navdata) EXPECT_FALSE(a.sample.stamp >= 4.0 && a.sample.stamp < 5.0);
    for (const auto& a : d.sonar) EXPECT_FALSE(a.sample.stamp >= 4.0 && a.sample.stamp < 5.0);
  }
  EXPECT_EQ(glitched, 1);
  EXPECT_EQ(corrupt, 4);
  ASSERT_EQ(kinds.size(), 4u);
  EXPECT_EQ(kinds[0], Corruption::kWrongSize);
  EXPECT_EQ(kinds[1], Corruption::kWrongEncoding);
  EXPECT_EQ(kinds[2], Corruption::kTruncated);
}

TEST(SensorLink, SpikesAtTheirRate) {
  FaultParams f;
  f.imu_spike_rate = 1.0;
  SensorLink link(LinkParams{}, f, 9);
  int spiked = 0;
  for (const Delivery& d : RunLink(&link, 30 * 60)) {
    for (const auto& a : d.imu) {
      const Eigen::Vector3d dg = a.sample.angular_velocity - Eigen::Vector3d(0.01, 0.02, 0.03);
      if (dg.norm() > 1e-12) {
        ++spiked;
        EXPECT_NEAR(dg.cwiseAbs().maxCoeff(), 4.0, 1e-12);
        EXPECT_NEAR(dg.cwiseAbs().sum(), 4.0, 1e-12);  // one axis
      }
    }
  }
  EXPECT_EQ(static_cast<uint64_t>(spiked), link.Spikes());
  EXPECT_NEAR(spiked, 60, 4 * std::sqrt(60.0));
}

TEST(SensorLink, ASeedFixesEveryDelayAndLoss) {
  LinkParams l;
  l.stamp_on_arrival = true;
  l.navdata = {0.025, 0.015};
  l.video = {0.075, 0.1};
  l.frame_drop_rate = 0.05;
  l.freeze_rate = 0.5;
  const auto summary = [&](uint64_t seed) {
    SensorLink link(l, FaultParams{}, seed);
    std::vector<double> out;
    for (const Delivery& d : RunLink(&link, 600)) {
      for (const auto& a : d.imu) out.push_back(a.stamp);
      for (const auto& fr : d.frames) out.push_back(fr.stamp);
    }
    return out;
  };
  EXPECT_EQ(summary(4), summary(4));
  EXPECT_NE(summary(4), summary(5));
}

// Through the codec: every frame encoded, a lost frame a lost packet, decoded on arrival: the frames
// after a loss come damaged until the next IDR frame (every keyframe_interval frames), clean after.
TEST(SensorLink, H264FramesAreDamagedFromALossToTheNextKeyframe) {
  constexpr int kW = 64, kH = 48;
  LinkParams l;
  l.h264 = true;
  l.bitrate_kbps = 1000;
  l.keyframe_interval = 10;
  const auto run = [&](double drop_rate, uint64_t seed, std::vector<std::vector<uint8_t>>* images,
                       std::vector<bool>* damaged, std::vector<uint64_t>* indices) {
    LinkParams p = l;
    p.frame_drop_rate = drop_rate;
    SensorLink link(p, FaultParams{}, seed, kW, kH);
    EXPECT_FALSE(link.Transparent());
    for (int k = 0; k < 60; ++k) {
      PeriodOutput period = Period(k);
      period.frame.rgb.resize(kW * kH * 3);
      for (int y = 0; y < kH; ++y) {
        for (int x = 0; x < kW; ++x) {  // a pattern moving a pixel a frame
          for (int c = 0; c < 3; ++c) period.frame.rgb[3 * (y * kW + x) + c] = static_cast<uint8_t>(((x + k) * 8 + y * 3 + c * 50) % 256);
        }
      }
      link.Push(&period);
      Delivery d;
      link.Deliver(period.end, &d);
      for (DeliveredFrame& f : d.frames) {
        EXPECT_EQ(f.frame.rgb.size(), static_cast<size_t>(kW * kH * 3));
        images->push_back(f.frame.rgb);
        damaged->push_back(f.decoded_with_errors);
        indices->push_back(f.frame.index);
      }
    }
  };
  std::vector<std::vector<uint8_t>> clean, lossy, again;
  std::vector<bool> clean_damage, lossy_damage, again_damage;
  std::vector<uint64_t> clean_index, lossy_index, again_index;
  run(0.0, 1, &clean, &clean_damage, &clean_index);
  ASSERT_EQ(clean.size(), 60u);
  for (bool d : clean_damage) EXPECT_FALSE(d);
  run(0.1, 3, &lossy, &lossy_damage, &lossy_index);
  run(0.1, 3, &again, &again_damage, &again_index);
  EXPECT_EQ(lossy, again);  // a seed fixes the losses and every decoded byte
  ASSERT_LT(lossy.size(), 60u);
  // Frame i (1-based index) is damaged exactly when a frame since the last IDR frame before it
  // (indices 1, 11, 21, ...: every 10th from the first) was lost.
  std::vector<bool> delivered(61, false);
  for (uint64_t i : lossy_index) delivered[i] = true;
  for (size_t j = 0; j < lossy_index.size(); ++j) {
    const uint64_t i = lossy_index[j];
    const uint64_t idr = (i - 1) / 10 * 10 + 1;
    bool lost_since = false;
    for (uint64_t k = idr; k < i; ++k) lost_since = lost_since || !delivered[k];
    EXPECT_EQ(lossy_damage[j], lost_since) << "frame " << i;
    if (!lost_since) {
      EXPECT_EQ(lossy[j], clean[i - 1]) << "frame " << i;  // bit for bit as without losses
    }
  }
}

TEST(SensorLink, BadParametersAreRefusedByName) {
  EXPECT_EQ(ValidateLink(LinkParams{}, FaultParams{}), "");
  LinkParams l;
  l.video.base = -0.1;
  EXPECT_NE(ValidateLink(l, FaultParams{}).find("video_latency"), std::string::npos);
  l = LinkParams{};
  l.frame_drop_rate = 1.0;
  EXPECT_NE(ValidateLink(l, FaultParams{}).find("frame_drop_rate"), std::string::npos);
  FaultParams f;
  f.corrupt_images = -1;
  EXPECT_NE(ValidateLink(LinkParams{}, f).find("fault_corrupt_images"), std::string::npos);
}

}  // namespace
}  // namespace imav::sim
