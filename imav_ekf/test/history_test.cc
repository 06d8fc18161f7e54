// The delayed-measurement history: a measurement counts at its own stamp, whenever it arrives.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <random>

#include "imav_ekf/filter.h"
#include "synthetic.h"

namespace imav::ekf {
namespace {

// The largest absolute difference between two estimates (state and covariance).
double Difference(const Estimate& a, const Estimate& b) {
  double d = 0.0;
  d = std::max(d, (a.x.p - b.x.p).cwiseAbs().maxCoeff());
  d = std::max(d, (a.x.v - b.x.v).cwiseAbs().maxCoeff());
  d = std::max(d, (a.x.q.coeffs() - b.x.q.coeffs()).cwiseAbs().maxCoeff());
  d = std::max(d, (a.x.bg - b.x.bg).cwiseAbs().maxCoeff());
  d = std::max(d, (a.x.ba - b.x.ba).cwiseAbs().maxCoeff());
  d = std::max(d, (a.P - b.P).cwiseAbs().maxCoeff());
  return d;
}

Estimate FinalEstimate(const std::vector<test::Event>& events, const FilterParams& params) {
  Ekf ekf(params);
  for (const test::Event& e : events) test::Feed(ekf, e);
  EXPECT_EQ(ekf.state(), FilterState::kRunning);
  return ekf.estimate();
}

std::vector<test::Event> WithArrival(std::vector<test::Event> events, double delay) {
  for (test::Event& e : events) {
    if (e.kind != test::Event::kImu) e.arrival = (e.kind == test::Event::kPose ? e.pose.t : e.arrival) + delay;
  }
  std::stable_sort(events.begin(), events.end(), [](const test::Event& a, const test::Event& b) {
    if (a.arrival != b.arrival) return a.arrival < b.arrival;
    return a.kind > b.kind;  // a measurement before the IMU sample of the same instant
  });
  return events;
}

// On time: every pose reaches the filter before the IMU passes its stamp (it waits in the queue
// and is applied when the IMU reaches it). Delayed: every pose arrives 100 ms late (20 IMU
// samples) and is applied at its stamp with re-propagation. Same maths in the same order.
TEST(History, DelayedPoseEqualsTheSamePoseOnTime) {
  test::SensorConfig cfg;
  const test::Run run = test::MakeRun(4.0, cfg, 3);
  const FilterParams params = test::MatchingParams(cfg);
  const Estimate on_time = FinalEstimate(WithArrival(run.events, -1e-4), params);
  const Estimate delayed = FinalEstimate(WithArrival(run.events, 0.1), params);
  std::printf("delayed vs on time: largest difference %.3g\n", Difference(on_time, delayed));
  EXPECT_EQ(Difference(on_time, delayed), 0.0);  // bit-identical
}

// Shuffling the arrival order of the measurements within 0.3 s (all inside the 0.5 s history)
// gives the same estimate and the same update statistics. The shuffle starts once the filter has
// initialised: which pose initialises it depends on arrival (the first one the IMU has reached).
TEST(History, ArrivalOrderDoesNotChangeTheResult) {
  test::SensorConfig cfg;
  const test::Run run = test::MakeRun(4.0, cfg, 4);
  const FilterParams params = test::MatchingParams(cfg);
  std::vector<test::Event> shuffled = run.events;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> jitter(0.0, 0.3);
  for (test::Event& e : shuffled) {
    if (e.kind != test::Event::kImu && e.arrival > 1.5) e.arrival += jitter(rng);
  }
  std::stable_sort(shuffled.begin(), shuffled.end(),
                   [](const test::Event& a, const test::Event& b) { return a.arrival < b.arrival; });
  Ekf a(params), b(params);
  for (const test::Event& e : run.events) test::Feed(a, e);
  for (const test::Event& e : shuffled) test::Feed(b, e);
  std::printf("shuffled vs ordered: largest difference %.3g\n", Difference(a.estimate(), b.estimate()));
  EXPECT_EQ(Difference(a.estimate(), b.estimate()), 0.0);  // bit-identical
  for (int i = 0; i < kNumInputs; ++i) {
    EXPECT_EQ(a.counters().updates.accepted[i], b.counters().updates.accepted[i]) << InputName(Input(i));
    EXPECT_EQ(a.counters().updates.rejected[i], b.counters().updates.rejected[i]) << InputName(Input(i));
  }
}

class RunningFilter : public ::testing::Test {
 protected:
  void SetUp() override {
    run_ = test::MakeRun(3.0, cfg_, 5);
    ekf_ = std::make_unique<Ekf>(test::MatchingParams(cfg_));
    for (const test::Event& e : run_.events) test::Feed(*ekf_, e);
    ASSERT_EQ(ekf_->state(), FilterState::kRunning);
  }
  PoseMeasurement TruePoseAt(double t) const {
    PoseMeasurement m;
    const test::Truth truth = test::TrajectoryAt(t);
    m.t = t;
    m.p = truth.x.p;
    m.q = truth.x.q;
    m.cov = Matrix6d::Identity() * 0.01;
    return m;
  }
  test::SensorConfig cfg_;
  test::Run run_;
  std::unique_ptr<Ekf> ekf_;
};

TEST_F(RunningFilter, TooOldIsDroppedCountedAndChangesNothing) {
  const Estimate before = ekf_->estimate();
  const double now = before.t;
  const InputReport r = ekf_->AddPose(TruePoseAt(now - 0.6));  // history is 0.5 s
  EXPECT_EQ(r.result, InputResult::kDropped);
  EXPECT_NE(r.message.find("older than the history"), std::string::npos) << r.message;
  EXPECT_EQ(ekf_->counters().dropped_too_old, 1u);
  EXPECT_EQ(Difference(before, ekf_->estimate()), 0.0);
  AltitudeMeasurement alt{now - 0.7, 1.0};
  EXPECT_EQ(ekf_->AddAltitude(alt).result, InputResult::kDropped);
  EXPECT_EQ(ekf_->counters().dropped_too_old, 2u);
}

TEST_F(RunningFilter, NewerThanTheImuWaitsUntilTheImuReachesIt) {
  const Estimate before = ekf_->estimate();
  const uint32_t accepted = ekf_->counters().updates.accepted[0];
  const double now = before.t;
  EXPECT_EQ(ekf_->AddPose(TruePoseAt(now + 0.012)).result, InputResult::kQueued);
  EXPECT_EQ(Difference(before, ekf_->estimate()), 0.0);
  ImuSample s;
  for (int k = 1; k <= 3; ++k) {
    const test::Truth truth = test::TrajectoryAt(now + 0.005 * k);
    s = ImuSample{truth.t, truth.omega_body + cfg_.gyro_bias0, truth.force_body + cfg_.accel_bias0};
    ekf_->AddImu(s);
    EXPECT_EQ(ekf_->counters().updates.accepted[0], accepted + (k == 3 ? 1u : 0u)) << "IMU at +" << 5 * k << " ms";
  }
}

TEST_F(RunningFilter, ExactDuplicateIsDroppedOnce) {
  const double now = ekf_->estimate().t;
  const PoseMeasurement m = TruePoseAt(now - 0.05);
  Ekf twin = *ekf_;
  EXPECT_EQ(ekf_->AddPose(m).result, InputResult::kApplied);
  EXPECT_EQ(twin.AddPose(m).result, InputResult::kApplied);
  const InputReport again = twin.AddPose(m);
  EXPECT_EQ(again.result, InputResult::kDropped);
  EXPECT_NE(again.message.find("duplicate"), std::string::npos);
  EXPECT_EQ(twin.counters().duplicates, 1u);
  EXPECT_EQ(Difference(ekf_->estimate(), twin.estimate()), 0.0);
}

// Two different poses with one stamp are both fused, in value order, whichever arrives first.
TEST_F(RunningFilter, SameStampDifferentValuesFuseInEitherOrder) {
  const double now = ekf_->estimate().t;
  PoseMeasurement a = TruePoseAt(now - 0.07), b = a;
  b.p.x() += 0.05;
  Ekf twin = *ekf_;
  ekf_->AddPose(a);
  ekf_->AddPose(b);
  twin.AddPose(b);
  twin.AddPose(a);
  EXPECT_EQ(Difference(ekf_->estimate(), twin.estimate()), 0.0);
  EXPECT_EQ(ekf_->counters().updates.accepted, twin.counters().updates.accepted);
}

}  // namespace
}  // namespace imav::ekf
