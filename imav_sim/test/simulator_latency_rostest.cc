// The lockstep command latency: a take-off sent in answer to tick k acts from that tick's instant
// t_k (command_latency_frames 0) or from the next camera instant t_k + 1/30 s (1). Navdata reports
// the drone's state at its own stamp (50 Hz), so every sample stamped up to the moment it acts
// says landed, and the first one after it says taking off. A take-off a period late would still
// read landed there: the first sample comes at most 20 ms after that moment.
#include <gtest/gtest.h>
#include <imav_msgs/Navdata.h>
#include <imav_msgs/SimTick.h>
#include <ros/ros.h>
#include <std_msgs/Empty.h>

#include <chrono>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

#include "imav_common/names.h"

namespace imav {
namespace {

constexpr int kTakeoffTick = 10;  // answered with the take-off, once the drone has settled

class Pilot {
 public:
  Pilot() {
    takeoff_pub_ = nh_.advertise<std_msgs::Empty>(topics::kTakeoff, 10);
    ack_pub_ = nh_.advertise<imav_msgs::SimTick>(topics::kSimAck, 10);
    subs_.push_back(nh_.subscribe(topics::kSimTick, 10, &Pilot::OnTick, this));
    subs_.push_back(nh_.subscribe<imav_msgs::Navdata>(topics::kNavdata, 200, [this](const imav_msgs::NavdataConstPtr& m) {
      std::lock_guard<std::mutex> l(mutex_);
      navdata_.emplace_back(m->header.stamp.toSec(), m->state);
    }));
  }

  bool Connected() const { return takeoff_pub_.getNumSubscribers() > 0 && ack_pub_.getNumSubscribers() > 0; }

  std::mutex mutex_;
  std::vector<std::pair<double, int>> navdata_;  // stamp, state
  std::vector<double> ticks_;                     // stamps of the ticks counted, from the first
  int connected_ticks_ = 0;
  double takeoff_tick_ = -1.0, last_tick_ = 0.0;

 private:
  void OnTick(const imav_msgs::SimTickConstPtr& tick) {
    bool takeoff = false;
    {
      std::lock_guard<std::mutex> l(mutex_);
      last_tick_ = tick->header.stamp.toSec();
      if (Connected() && !navdata_.empty()) {
        ++connected_ticks_;
        ticks_.push_back(last_tick_);
      }
      takeoff = connected_ticks_ == kTakeoffTick;
      if (takeoff) takeoff_tick_ = last_tick_;
    }
    if (takeoff) {
      takeoff_pub_.publish(std_msgs::Empty());
      // Another TCP connection than the ack's, which keeps no order across topics: give it time
      // to arrive first (the simulator waits for the ack meanwhile).
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    ack_pub_.publish(*tick);
  }

  ros::NodeHandle nh_;
  ros::Publisher takeoff_pub_, ack_pub_;
  std::vector<ros::Subscriber> subs_;
};

TEST(SimulatorLatency, TakeoffActsAfterTheConfiguredLatency) {
  int latency_frames = -1;
  ASSERT_TRUE(ros::param::get("~latency_frames", latency_frames));
  Pilot pilot;
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (std::chrono::steady_clock::now() < until) {
    {
      std::lock_guard<std::mutex> l(pilot.mutex_);
      if (pilot.takeoff_tick_ > 0 && pilot.last_tick_ > pilot.takeoff_tick_ + 0.5) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::lock_guard<std::mutex> l(pilot.mutex_);
  ASSERT_GT(pilot.takeoff_tick_, 0.0) << "the simulator never connected or ticked";
  // Camera instants fall on whole physics steps, 33 or 34 ms apart: the one it acts at is a tick's.
  ASSERT_GT(pilot.ticks_.size(), static_cast<size_t>(kTakeoffTick + latency_frames));
  const double acts = pilot.ticks_[kTakeoffTick - 1 + latency_frames];
  ASSERT_EQ(pilot.ticks_[kTakeoffTick - 1], pilot.takeoff_tick_);
  int before = 0, after = 0;
  for (const auto& [stamp, state] : pilot.navdata_) {
    if (stamp <= acts + 1e-6) {
      ++before;
      EXPECT_EQ(state, imav_msgs::Navdata::LANDED) << "at t=" << stamp << ", the take-off acts at " << acts;
    } else {
      ++after;
      EXPECT_EQ(state, imav_msgs::Navdata::TAKING_OFF) << "at t=" << stamp << ", the take-off acts at " << acts;
      EXPECT_LE(stamp, acts + 1.0 / 50.0 + 1e-6) << "navdata runs at 50 Hz";
      break;
    }
  }
  EXPECT_GT(before, 5);
  EXPECT_EQ(after, 1);
}

}  // namespace
}  // namespace imav

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "simulator_latency_rostest");
  return RUN_ALL_TESTS();
}
