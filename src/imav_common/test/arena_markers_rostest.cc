// The nodelet path end to end: a manager loads the arena markers nodelet, whose latched output
// must describe the same arena the library loads.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <visualization_msgs/MarkerArray.h>

#include "imav_common/arena.h"
#include "imav_common/names.h"

TEST(ArenaMarkersNodelet, PublishesEverySolidAndBar) {
  ros::NodeHandle nh, pnh("~");
  std::string path;
  ASSERT_TRUE(pnh.getParam("arena_file", path));
  const imav::Arena arena = imav::LoadArena(path);

  visualization_msgs::MarkerArray::ConstPtr received;
  ros::Subscriber sub = nh.subscribe<visualization_msgs::MarkerArray>(
      imav::topics::kArenaMarkers, 1, [&](const visualization_msgs::MarkerArray::ConstPtr& m) { received = m; });
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(20.0);
  while (!received && ros::WallTime::now() < deadline) {
    ros::spinOnce();
    ros::WallDuration(0.01).sleep();
  }
  ASSERT_TRUE(received) << "no message on " << imav::topics::kArenaMarkers;
  const size_t bars = arena.door.bars.size() + arena.window.bars.size();
  EXPECT_EQ(received->markers.size(), arena.solids.size() + bars + 2);  // + landing zone, take-off
  for (const auto& m : received->markers) EXPECT_EQ(m.header.frame_id, arena.world_frame);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "arena_markers_rostest");
  return RUN_ALL_TESTS();
}
