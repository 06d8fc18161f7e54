// imav_sim/TopicProbe (benchmark only): one subscriber to every topic of the simulator. After
// ~sim_seconds of simulated time it prints the real-time factor (simulated over wall seconds, from
// the first to the last /clock it saw) and the message counts, then shuts its process down.
// Loaded into the simulator's manager it receives zero-copy, as the stack's nodelets do; run
// standalone (its own process) every message is serialised to it, as to rosbag or rviz.
// Used by benchmarks/sim_rtf.launch with the simulator free running as fast as possible.
#include <imav_msgs/Collision.h>
#include <imav_msgs/LandmarkDetections.h>
#include <imav_msgs/Navdata.h>
#include <imav_msgs/SimTick.h>
#include <nav_msgs/Odometry.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/Range.h>
#include <tf2_msgs/TFMessage.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <mutex>

#include "imav_common/names.h"

namespace imav::sim {

class TopicProbeNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    getPrivateNodeHandle().param("sim_seconds", sim_seconds_, sim_seconds_);
    if (!(sim_seconds_ > 0.0)) {
      NODELET_FATAL("~sim_seconds must be positive, got %g", sim_seconds_);
      ros::requestShutdown();
      return;
    }
    // The clock first: messages are counted from the first /clock on, as its time is.
    subs_.push_back(nh.subscribe("/clock", 1000, &TopicProbeNodelet::OnClock, this));
    namespace t = topics;
    const std::vector<ros::Subscriber> counted = {
        Count<sensor_msgs::Imu>(nh, t::kImu, 1000),
        Count<imav_msgs::Navdata>(nh, t::kNavdata, 1000),
        Count<sensor_msgs::Range>(nh, t::kSonar, 1000),
        Count<sensor_msgs::Image>(nh, t::kFrontImage, 100),
        Count<sensor_msgs::CameraInfo>(nh, t::kFrontCameraInfo, 100),
        Count<nav_msgs::Odometry>(nh, t::kGroundTruth, 1000),
        Count<imav_msgs::LandmarkDetections>(nh, t::kGroundTruthCorners, 100),
        Count<imav_msgs::Collision>(nh, t::kCollision, 100),
        Count<imav_msgs::SimTick>(nh, t::kSimTick, 100),
        Count<tf2_msgs::TFMessage>(nh, "/tf", 1000)};
    subs_.insert(subs_.end(), counted.begin(), counted.end());
  }

  template <typename M>
  ros::Subscriber Count(ros::NodeHandle& nh, const std::string& topic, int queue) {
    {
      std::lock_guard<std::mutex> lock(mutex_);  // earlier topics' callbacks may already run
      counts_[topic] = 0;                         // listed even if nothing comes
    }
    return nh.subscribe<M>(topic, queue, [this, topic](const boost::shared_ptr<const M>&) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (started_ && !done_) ++counts_[topic];
    });
  }

  void OnClock(const rosgraph_msgs::ClockConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (done_) return;
    const double s = m->clock.toSec();
    const auto now = std::chrono::steady_clock::now();
    if (!started_) {
      started_ = true;
      first_sim_ = s;
      first_wall_ = now;
    }
    if (s - first_sim_ < sim_seconds_) return;
    done_ = true;
    const double sim = s - first_sim_, wall = std::chrono::duration<double>(now - first_wall_).count();
    std::printf("simulator nodelet: %.2f sim s in %.3f wall s: real-time factor %.1f\n", sim, wall, sim / wall);
    for (const auto& [topic, n] : counts_) {
      std::printf("  %-28s %7ld messages (%.1f per sim s)\n", topic.c_str(), n, n / sim);
    }
    std::fflush(stdout);
    ros::requestShutdown();
  }

  double sim_seconds_ = 20.0;
  std::vector<ros::Subscriber> subs_;
  std::mutex mutex_;
  std::map<std::string, long> counts_;
  bool started_ = false, done_ = false;
  double first_sim_ = 0.0;
  std::chrono::steady_clock::time_point first_wall_;
};

}  // namespace imav::sim

PLUGINLIB_EXPORT_CLASS(imav::sim::TopicProbeNodelet, nodelet::Nodelet)
