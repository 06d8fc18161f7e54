// The nodelet end to end: camera_info, the static mount on tf, and detections synthesised from
// the arena for a known drone pose; every method's pnp/frame estimate and pose topic must give
// that pose back (noise-free: to 1e-4 m and 1e-5 rad; epnp only reports), and a message with too
// few valid corners must give a frame whose estimates all say why they failed.
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <gtest/gtest.h>
#include <imav_msgs/LandmarkDetections.h>
#include <imav_msgs/PnpFrame.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <tf2_ros/static_transform_broadcaster.h>

#include <Eigen/Geometry>
#include <map>

#include "imav_common/arena.h"
#include "imav_common/camera_model.h"
#include "imav_common/names.h"
#include "imav_common/ros/landmark_conversion.h"
#include "imav_common/so3.h"
#include "imav_pnp/pnp.h"

namespace imav::pnp {
namespace {

geometry_msgs::TransformStamped ToTf(const Eigen::Isometry3d& T, const char* parent, const char* child) {
  geometry_msgs::TransformStamped m;
  m.header.frame_id = parent;
  m.child_frame_id = child;
  const Eigen::Quaterniond q(T.linear());
  m.transform.translation.x = T.translation().x();
  m.transform.translation.y = T.translation().y();
  m.transform.translation.z = T.translation().z();
  m.transform.rotation.w = q.w();
  m.transform.rotation.x = q.x();
  m.transform.rotation.y = q.y();
  m.transform.rotation.z = q.z();
  return m;
}

Eigen::Isometry3d FromPose(const geometry_msgs::Pose& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(p.orientation.w, p.orientation.x, p.orientation.y, p.orientation.z).toRotationMatrix();
  T.translation() << p.position.x, p.position.y, p.position.z;
  return T;
}

class PnpNodeletTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ros::NodeHandle pnh("~");
    std::string arena_file, camera_file, mount_file;
    ASSERT_TRUE(pnh.getParam("arena_file", arena_file));
    ASSERT_TRUE(pnh.getParam("camera_info_file", camera_file));
    ASSERT_TRUE(pnh.getParam("camera_mount_file", mount_file));
    arena_ = LoadArena(arena_file);
    camera_ = LoadCameraInfoYaml(camera_file);
    mount_ = LoadCameraMount(mount_file);

    info_pub_ = nh_.advertise<sensor_msgs::CameraInfo>(topics::kFrontCameraInfo, 1, true);
    sensor_msgs::CameraInfo info;
    info.header.frame_id = frames::kFrontCameraOptical;
    info.width = camera_.width;
    info.height = camera_.height;
    info.distortion_model = "plumb_bob";
    info.D.assign(camera_.D.begin(), camera_.D.end());
    for (int i = 0; i < 9; ++i) info.K[i] = camera_.K(i / 3, i % 3);
    info_pub_.publish(info);
    tf_broadcaster_.sendTransform({ToTf(mount_.base_to_camera_link, frames::kBase, frames::kFrontCamera),
                                   ToTf(mount_.camera_link_to_optical, frames::kFrontCamera, frames::kFrontCameraOptical)});

    detections_pub_ = nh_.advertise<imav_msgs::LandmarkDetections>(topics::kLandmarks, 10);
    frame_sub_ = nh_.subscribe<imav_msgs::PnpFrame>(topics::kPnpFrame, 20, [this](const imav_msgs::PnpFrame::ConstPtr& f) {
      frames_[f->header.stamp] = f;
    });
    for (Method m : AllMethods()) {
      const std::string name = MethodName(m);
      pose_subs_.push_back(nh_.subscribe<geometry_msgs::PoseWithCovarianceStamped>(
          std::string(topics::kPnpPosePrefix) + name + "/pose", 20,
          [this, name](const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& p) { poses_[name][p->header.stamp] = p; }));
    }
    // A hovering drone 9 m in front of the façade, slightly yawed and pitched.
    world_to_base_.linear() = RotationFromRpy(0.02, -0.03, 0.06);
    world_to_base_.translation() << arena_.FacadeX() - 9.0, 0.3, 1.4;
  }

  imav_msgs::LandmarkDetections Detections(const ros::Time& stamp) const {
    imav_msgs::LandmarkDetections d;
    d.header.stamp = stamp;
    d.header.frame_id = frames::kFrontCameraOptical;
    d.image_width = camera_.width;
    d.image_height = camera_.height;
    const Eigen::Isometry3d optical_in_world = world_to_base_ * mount_.BaseToOptical();
    for (const Landmark* l : arena_.Landmarks()) {
      std::array<Eigen::Vector2d, 4> raw, ideal;
      for (int k = 0; k < 4; ++k) {
        EXPECT_TRUE(camera_.Project(optical_in_world.inverse() * l->outer_corners[k], &raw[k]));
        EXPECT_TRUE(camera_.UndistortPixel(raw[k], &ideal[k]));
      }
      d.landmarks.push_back(ToLandmarkMsg(l->id, 1.0, raw, ideal, {0.5, 0.5, 0.5, 0.5}, {true, true, true, true}));
    }
    return d;
  }

  // Publishes d (restamped each time) until a frame for it comes back whose estimates pass `done`.
  imav_msgs::PnpFrame::ConstPtr PublishUntil(imav_msgs::LandmarkDetections d,
                                             const std::function<bool(const imav_msgs::PnpFrame&)>& done) {
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(30.0);
    while (ros::WallTime::now() < deadline) {
      d.header.stamp = ros::Time(100.0 + 0.1 * ++count_);
      detections_pub_.publish(d);
      const ros::WallTime wait = ros::WallTime::now() + ros::WallDuration(0.3);
      while (ros::WallTime::now() < wait) {
        ros::spinOnce();
        auto it = frames_.find(d.header.stamp);
        if (it != frames_.end() && done(*it->second)) {
          // Let the pose topics (published before the frame) arrive too.
          for (int k = 0; k < 20; ++k) {
            ros::spinOnce();
            ros::WallDuration(0.01).sleep();
          }
          return it->second;
        }
        ros::WallDuration(0.005).sleep();
      }
    }
    return nullptr;
  }

  ros::NodeHandle nh_;
  Arena arena_;
  CameraModel camera_;
  CameraMount mount_;
  Eigen::Isometry3d world_to_base_ = Eigen::Isometry3d::Identity();
  ros::Publisher info_pub_, detections_pub_;
  tf2_ros::StaticTransformBroadcaster tf_broadcaster_;
  ros::Subscriber frame_sub_;
  std::vector<ros::Subscriber> pose_subs_;
  std::map<ros::Time, imav_msgs::PnpFrame::ConstPtr> frames_;
  std::map<std::string, std::map<ros::Time, geometry_msgs::PoseWithCovarianceStamped::ConstPtr>> poses_;
  int count_ = 0;
};

TEST_F(PnpNodeletTest, EveryMethodGivesTheDronePoseBack) {
  const auto frame = PublishUntil(Detections(ros::Time(0)), [](const imav_msgs::PnpFrame& f) {
    for (const auto& e : f.estimates) {
      if (e.method != "epnp" && !e.ok) return false;
    }
    return !f.estimates.empty();
  });
  ASSERT_TRUE(frame) << "no pnp/frame with every method ok (besides epnp) within 30 s";
  EXPECT_EQ(frame->header.frame_id, frames::kWorld);
  ASSERT_EQ(frame->estimates.size(), AllMethods().size());
  for (const auto& e : frame->estimates) {
    EXPECT_EQ(e.num_points, 8u) << e.method;
    if (e.method == "epnp") continue;  // coplanar-degenerate by design (epnp_coplanar_test)
    const Eigen::Isometry3d base = FromPose(e.base_in_world.pose);
    EXPECT_LT((base.translation() - world_to_base_.translation()).norm(), 1e-4) << e.method;
    EXPECT_LT(RotationAngle(base.linear(), world_to_base_.linear()), 1e-5) << e.method;
    EXPECT_LT(e.reproj_rms_px, 1e-3) << e.method;
    EXPECT_GT(e.time_us, 0.0) << e.method;
    // world_in_camera is x_cam = R X_world + t.
    const Eigen::Isometry3d world_in_camera = FromPose(e.world_in_camera);
    const Eigen::Isometry3d expected = (world_to_base_ * mount_.BaseToOptical()).inverse();
    EXPECT_LT((world_in_camera.translation() - expected.translation()).norm(), 1e-4) << e.method;
    const auto pose_it = poses_[e.method].find(frame->header.stamp);
    ASSERT_NE(pose_it, poses_[e.method].end()) << "no pnp/" << e.method << "/pose with the frame's stamp";
    const auto& pose = *pose_it->second;
    EXPECT_EQ(pose.header.frame_id, frames::kWorld);
    EXPECT_LT((FromPose(pose.pose.pose).translation() - world_to_base_.translation()).norm(), 1e-4) << e.method;
    for (int i = 0; i < 6; ++i) {
      EXPECT_GT(pose.pose.covariance[7 * i], 0.0) << e.method << " covariance diagonal " << i;
      EXPECT_EQ(pose.pose.covariance[6 * i + i], e.base_in_world.covariance[6 * i + i]);
    }
    // Seen from 9 m with 0.5 px corners the drone is known to decimetres along the view axis,
    // centimetres across it: the covariance must say so.
    EXPECT_LT(std::sqrt(pose.pose.covariance[0]), 0.5) << e.method;
    EXPECT_LT(std::sqrt(pose.pose.covariance[7]), 0.1) << e.method;
  }
}

TEST_F(PnpNodeletTest, TooFewValidCornersGiveAFrameThatSaysWhy) {
  imav_msgs::LandmarkDetections d = Detections(ros::Time(0));
  d.landmarks.pop_back();  // the window
  d.landmarks[0].corner_valid[2] = false;
  // Wait past the start-up frames that report the missing camera_info.
  const auto frame = PublishUntil(d, [](const imav_msgs::PnpFrame& f) {
    for (const auto& e : f.estimates) {
      if (e.status.find("camera_info") != std::string::npos) return false;
    }
    return !f.estimates.empty();
  });
  ASSERT_TRUE(frame);
  ASSERT_EQ(frame->estimates.size(), AllMethods().size());
  for (const auto& e : frame->estimates) {
    EXPECT_FALSE(e.ok) << e.method;
    EXPECT_EQ(e.num_points, 3u);
    EXPECT_NE(e.status.find("fewer than 4 points"), std::string::npos) << e.status;
  }
}

}  // namespace
}  // namespace imav::pnp

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "pnp_nodelet_rostest");
  return RUN_ALL_TESTS();
}
