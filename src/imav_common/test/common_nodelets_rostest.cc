// The nodelet path end to end: nodelet_stack loads imav_common's nodelets, whose outputs must
// describe the same arena and mount the library loads; nodelet_stack refuses bad lists.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include <sys/wait.h>

#include <cstdlib>
#include <string>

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

// nodelet_stack's exit status with ~nodelets set to `list` (left unset if `list` is invalid).
int StackExitStatus(const std::string& name, XmlRpc::XmlRpcValue list) {
  if (list.valid()) ros::param::set("/" + name + "/nodelets", list);
  const std::string command = "rosrun imav_common nodelet_stack __name:=" + name + " > /dev/null 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

XmlRpc::XmlRpcValue Entry(const std::string& name, const std::string& type) {
  XmlRpc::XmlRpcValue e;
  e["name"] = name;
  if (!type.empty()) e["type"] = type;
  return e;
}

XmlRpc::XmlRpcValue ListOf(const XmlRpc::XmlRpcValue& entry) {
  XmlRpc::XmlRpcValue list;
  list.setSize(1);
  list[0] = entry;
  return list;
}

TEST(NodeletStack, RefusesBadListsAndUnknownNodelets) {
  XmlRpc::XmlRpcValue empty;
  empty.setSize(0);
  // nodelet_stack's own statuses: 3 for a bad list, 4 for a nodelet that does not load.
  constexpr int kBadList = 3, kLoadFailed = 4;
  EXPECT_EQ(StackExitStatus("unset_stack", XmlRpc::XmlRpcValue()), kBadList);
  EXPECT_EQ(StackExitStatus("empty_stack", empty), kBadList);
  EXPECT_EQ(StackExitStatus("string_stack", XmlRpc::XmlRpcValue("imav_common/ArenaMarkers")), kBadList);
  EXPECT_EQ(StackExitStatus("typeless_stack", ListOf(Entry("a", ""))), kBadList);
  EXPECT_EQ(StackExitStatus("bad_type_stack", ListOf(Entry("a", "NoPackage"))), kBadList);
  EXPECT_EQ(StackExitStatus("half_type_stack", ListOf(Entry("a", "imav_common/"))), kBadList);
  EXPECT_EQ(StackExitStatus("bad_name_stack", ListOf(Entry("1 a", "imav_common/ArenaMarkers"))), kBadList);
  EXPECT_EQ(StackExitStatus("unknown_stack", ListOf(Entry("a", "imav_common/NoSuchNodelet"))), kLoadFailed);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "common_nodelets_rostest");
  return RUN_ALL_TESTS();
}
