// imav_sim_topic_probe: one subscriber to every topic of the simulator nodelet; after ~sim_seconds
// of simulated time it prints the real-time factor (simulated over wall seconds, measured from the
// first to the last /clock it saw) and the message counts, then exits. Used by
// benchmarks/sim_rtf.launch with the simulator free running as fast as possible.
#include <imav_msgs/Collision.h>
#include <imav_msgs/LandmarkDetections.h>
#include <imav_msgs/Navdata.h>
#include <imav_msgs/SimTick.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/Range.h>
#include <std_msgs/Empty.h>
#include <tf2_msgs/TFMessage.h>

#include <chrono>
#include <map>

#include "imav_common/names.h"

namespace {

std::map<std::string, long> counts;

template <typename M>
ros::Subscriber Count(ros::NodeHandle& nh, const std::string& topic, int queue) {
  return nh.subscribe<M>(topic, queue, [topic](const boost::shared_ptr<const M>&) { ++counts[topic]; });
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "imav_sim_topic_probe");
  ros::NodeHandle nh, pnh("~");
  double sim_seconds = 20.0;
  pnh.param("sim_seconds", sim_seconds, sim_seconds);
  namespace t = imav::topics;
  std::vector<ros::Subscriber> subs = {
      Count<sensor_msgs::Imu>(nh, t::kImu, 1000), Count<imav_msgs::Navdata>(nh, t::kNavdata, 1000),
      Count<sensor_msgs::Range>(nh, t::kSonar, 1000), Count<sensor_msgs::Image>(nh, t::kFrontImage, 100),
      Count<sensor_msgs::CameraInfo>(nh, t::kFrontCameraInfo, 100), Count<nav_msgs::Odometry>(nh, t::kGroundTruth, 1000),
      Count<imav_msgs::LandmarkDetections>(nh, t::kGroundTruthCorners, 100),
      Count<imav_msgs::Collision>(nh, t::kCollision, 100), Count<imav_msgs::SimTick>(nh, t::kSimTick, 100),
      Count<tf2_msgs::TFMessage>(nh, "/tf", 1000)};
  bool started = false, done = false;
  double first_sim = 0, last_sim = 0;
  std::chrono::steady_clock::time_point first_wall, last_wall;
  ros::Subscriber clock = nh.subscribe<rosgraph_msgs::Clock>("/clock", 1000, [&](const rosgraph_msgs::ClockConstPtr& m) {
    const double s = m->clock.toSec();
    if (!started) {
      started = true;
      first_sim = s;
      first_wall = std::chrono::steady_clock::now();
    }
    last_sim = s;
    last_wall = std::chrono::steady_clock::now();
    if (last_sim - first_sim >= sim_seconds) done = true;
  });
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(300);
  while (ros::ok() && !done && std::chrono::steady_clock::now() < give_up) ros::spinOnce();
  const double wall = std::chrono::duration<double>(last_wall - first_wall).count();
  if (!done || wall <= 0) {
    ROS_ERROR("imav_sim_topic_probe: saw only %.2f s of sim time", last_sim - first_sim);
    return 1;
  }
  std::printf("simulator nodelet: %.2f sim s in %.3f wall s: real-time factor %.1f\n", last_sim - first_sim, wall,
              (last_sim - first_sim) / wall);
  for (const auto& [topic, n] : counts) std::printf("  %-28s %7ld messages (%.1f per sim s)\n", topic.c_str(), n, n / (last_sim - first_sim));
  return 0;
}
