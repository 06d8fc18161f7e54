// The nodelet path end to end: a manager loads imav_common's nodelets, whose outputs must describe
// the same arena and mount the library loads.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include "imav_common/arena.h"
#include "imav_common/camera_model.h"
#include "imav_common/names.h"
#include "imav_common/tf_conversions.h"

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

TEST(CameraMountTfNodelet, PublishesTheMountAsStaticTf) {
  ros::NodeHandle pnh("~");
  std::string path;
  ASSERT_TRUE(pnh.getParam("camera_mount_file", path));
  const imav::CameraMount mount = imav::LoadCameraMount(path);

  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener(buffer);
  std::string error;
  ASSERT_TRUE(buffer.canTransform(imav::frames::kBase, imav::frames::kFrontCameraOptical, ros::Time(0),
                                  ros::Duration(20.0), &error))
      << error;
  const auto stamped = buffer.lookupTransform(imav::frames::kBase, imav::frames::kFrontCameraOptical, ros::Time(0));
  const Eigen::Isometry3d base_to_optical = imav::FromTransformMsg(stamped.transform);
  EXPECT_TRUE(base_to_optical.isApprox(mount.BaseToOptical(), 1e-9));
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "common_nodelets_rostest");
  return RUN_ALL_TESTS();
}
