// A malformed arena file and bad parameters: the simulator nodelet refuses to start with a FATAL
// message naming the problem, publishes no ticks, and the nodelet manager stays up.
#include <gtest/gtest.h>
#include <imav_msgs/SimTick.h>
#include <nodelet/NodeletLoad.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Log.h>

#include <chrono>
#include <mutex>
#include <thread>

#include "imav_common/names.h"

namespace {

TEST(SimulatorBadInput, RefusesWithAClearMessageAndTheManagerSurvives) {
  ros::NodeHandle nh;
  std::mutex mutex;
  std::vector<std::string> fatal;
  int ticks = 0;
  auto log_sub = nh.subscribe<rosgraph_msgs::Log>("/rosout", 100, [&](const rosgraph_msgs::LogConstPtr& m) {
    std::lock_guard<std::mutex> l(mutex);
    if (m->level == rosgraph_msgs::Log::FATAL) fatal.push_back(m->msg);
  });
  auto count = [&](const imav_msgs::SimTickConstPtr&) {
    std::lock_guard<std::mutex> l(mutex);
    ++ticks;
  };
  auto tick_a = nh.subscribe<imav_msgs::SimTick>(std::string("/bad_arena/") + imav::topics::kSimTick, 10, count);
  auto tick_b = nh.subscribe<imav_msgs::SimTick>(std::string("/bad_param/") + imav::topics::kSimTick, 10, count);
  ros::AsyncSpinner spinner(1);
  spinner.start();
  // Listen to the manager's /rosout (this node and the manager publish it) before the failures are
  // logged, then load both simulators.
  const auto connected_by = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (log_sub.getNumPublishers() < 2 && std::chrono::steady_clock::now() < connected_by) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_TRUE(ros::service::waitForService("/manager/load_nodelet", ros::Duration(20.0)));
  for (const char* name : {"/bad_arena/simulator", "/bad_param/simulator"}) {
    nodelet::NodeletLoad load;
    load.request.name = name;
    load.request.type = "imav_sim/Simulator";
    ros::service::call("/manager/load_nodelet", load);  // loads (onInit refuses): success either way
  }

  auto has = [&](const std::string& needle) {
    for (const auto& f : fatal) {
      if (f.find(needle) != std::string::npos) return true;
    }
    return false;
  };
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (std::chrono::steady_clock::now() < until) {
    {
      std::lock_guard<std::mutex> l(mutex);
      if (has("arena") && has("imu_rate") && has("sun_direction")) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  std::this_thread::sleep_for(std::chrono::seconds(1));  // would-be ticks have time to arrive
  std::lock_guard<std::mutex> l(mutex);
  std::string all;
  for (const auto& f : fatal) all += f + "\n";
  EXPECT_TRUE(has("arena")) << all;            // names the file's problem
  EXPECT_TRUE(has("imu_rate")) << all;         // names the parameter
  EXPECT_TRUE(has("sun_direction")) << all;
  EXPECT_EQ(ticks, 0);
  std::vector<std::string> nodes;
  ASSERT_TRUE(ros::master::getNodes(nodes));
  EXPECT_NE(std::find(nodes.begin(), nodes.end(), "/manager"), nodes.end()) << "the nodelet manager died";
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "simulator_bad_input_rostest");
  return RUN_ALL_TESTS();
}
