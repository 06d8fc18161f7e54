// The nodelet end to end: a drone standing still at a known pose, its IMU at 200 Hz and PnP
// frames at 30 Hz (50 ms late, with a wrong estimate from another method beside the right one).
// Checks: no odometry before the first pose; a status for every frame, carrying its stamp; odometry
// and tf at the true pose once running; bad messages change nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <Eigen/Core>
#include <imav_msgs/FilterStatus.h>
#include <imav_msgs/PnpFrame.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "imav_common/names.h"

namespace {

const Eigen::Vector3d kPosition(1.0, 2.0, 0.05);
const double kYaw = 0.5;

class EkfNodeletTest : public ::testing::Test {
 protected:
  void SetUp() override {
    imu_pub_ = nh_.advertise<sensor_msgs::Imu>(imav::topics::kImu, 1000);
    frame_pub_ = nh_.advertise<imav_msgs::PnpFrame>(imav::topics::kPnpFrame, 100);
    odom_sub_ = nh_.subscribe<nav_msgs::Odometry>(imav::topics::kEkfOdom, 1000,
                                                  [this](const nav_msgs::OdometryConstPtr& m) { odoms_.push_back(m); });
    status_sub_ = nh_.subscribe<imav_msgs::FilterStatus>(
        imav::topics::kEkfStatus, 1000, [this](const imav_msgs::FilterStatusConstPtr& m) { statuses_.push_back(m); });
    ASSERT_TRUE(WaitFor([&] {
      return imu_pub_.getNumSubscribers() > 0 && frame_pub_.getNumSubscribers() > 0 &&
             odom_sub_.getNumPublishers() > 0 && status_sub_.getNumPublishers() > 0;
    })) << "the EKF nodelet did not connect";
  }

  template <typename F>
  bool WaitFor(F done, double seconds = 10.0) {
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(seconds);
    while (!done()) {
      if (ros::WallTime::now() > deadline) return false;
      ros::spinOnce();
      ros::WallDuration(0.001).sleep();
    }
    return true;
  }

  void PublishImu(double t, double accel_z = 9.81) {
    sensor_msgs::Imu m;
    m.header.stamp.fromSec(t);
    m.header.frame_id = imav::frames::kBase;
    m.orientation.w = 1.0;
    m.linear_acceleration.z = accel_z;
    imu_pub_.publish(m);
  }

  imav_msgs::PnpEstimate Estimate(const std::string& method, bool ok, const Eigen::Vector3d& p) {
    imav_msgs::PnpEstimate e;
    e.method = method;
    e.ok = ok;
    e.status = ok ? "ok" : "too few points";
    e.base_in_world.pose.position.x = p.x();
    e.base_in_world.pose.position.y = p.y();
    e.base_in_world.pose.position.z = p.z();
    e.base_in_world.pose.orientation.z = std::sin(kYaw / 2);
    e.base_in_world.pose.orientation.w = std::cos(kYaw / 2);
    for (int i = 0; i < 6; ++i) e.base_in_world.covariance[7 * i] = i < 3 ? 0.0025 : 0.0004;
    return e;
  }

  // Publishes a frame and waits for the status that reports it processed.
  imav_msgs::FilterStatusConstPtr PublishFrame(double stamp, bool refined_ok) {
    imav_msgs::PnpFrame f;
    f.header.stamp.fromSec(stamp);
    f.header.frame_id = imav::frames::kWorld;
    f.estimates.push_back(Estimate("epnp", true, kPosition + Eigen::Vector3d(5.0, 0.0, 0.0)));
    f.estimates.push_back(Estimate("refined", refined_ok, kPosition));
    frame_pub_.publish(f);
    imav_msgs::FilterStatusConstPtr found;
    WaitFor([&] {
      for (const auto& s : statuses_) {
        if (std::abs(s->last_frame_stamp.toSec() - stamp) < 1e-6) found = s;
      }
      return found != nullptr;
    });
    return found;
  }

  ros::NodeHandle nh_;
  ros::Publisher imu_pub_, frame_pub_;
  ros::Subscriber odom_sub_, status_sub_;
  std::vector<nav_msgs::OdometryConstPtr> odoms_;
  std::vector<imav_msgs::FilterStatusConstPtr> statuses_;
};

TEST_F(EkfNodeletTest, FusesTheChosenMethodAndReportsEveryFrame) {
  tf2_ros::Buffer tf_buffer;
  tf2_ros::TransformListener tf_listener(tf_buffer);
  const double t0 = 100.0;
  int frames = 0;
  double t = t0;
  for (int k = 0; k <= 600; ++k) {  // 3 s
    t = t0 + 0.005 * k;
    PublishImu(t);
    ros::WallDuration(0.0002).sleep();
    if (k % 7 != 6 || t < t0 + 0.3) continue;
    const double stamp = t - 0.05;
    const bool refined_ok = t > t0 + 0.4;  // the first frames: PnP failed, the filter stays UNINITIALISED
    const imav_msgs::FilterStatusConstPtr s = PublishFrame(stamp, refined_ok);
    ASSERT_TRUE(s) << "no ekf/status for the frame at " << stamp;
    ++frames;
    if (!refined_ok) {
      EXPECT_EQ(s->state, imav_msgs::FilterStatus::UNINITIALISED);
      EXPECT_NE(s->message.find("too few points"), std::string::npos) << s->message;
      EXPECT_TRUE(odoms_.empty()) << "odometry published before initialisation";
    } else {
      EXPECT_EQ(s->state, imav_msgs::FilterStatus::RUNNING) << s->message;
    }
  }
  ASSERT_TRUE(WaitFor([&] { return !odoms_.empty() && odoms_.back()->header.stamp.toSec() >= t - 1e-6; }));
  EXPECT_GT(frames, 50);

  const nav_msgs::Odometry& o = *odoms_.back();
  EXPECT_EQ(o.header.frame_id, imav::frames::kWorld);
  EXPECT_EQ(o.child_frame_id, imav::frames::kBase);
  const Eigen::Vector3d p(o.pose.pose.position.x, o.pose.pose.position.y, o.pose.pose.position.z);
  // 2.5 s of 5 cm poses of a still drone: the estimate averages them to well under a centimetre.
  EXPECT_LT((p - kPosition).norm(), 0.01) << p.transpose();
  const double yaw = 2.0 * std::atan2(o.pose.pose.orientation.z, o.pose.pose.orientation.w);
  EXPECT_NEAR(yaw, kYaw, 0.01);
  for (int i = 0; i < 6; ++i) {
    EXPECT_TRUE(std::isfinite(o.pose.covariance[7 * i]) && o.pose.covariance[7 * i] > 0.0) << i;
    EXPECT_TRUE(std::isfinite(o.twist.covariance[7 * i]) && o.twist.covariance[7 * i] > 0.0) << i;
  }
  const auto& last = statuses_.back();
  EXPECT_GT(last->pose_accepted, 50u);
  EXPECT_EQ(last->pose_rejected, 0u);
  EXPECT_GT(last->position_sigma_max, 0.0);
  EXPECT_LT(last->position_sigma_max, 0.05);

  // tf: world -> odom (static identity) -> base_link at the odometry's stamp.
  geometry_msgs::TransformStamped tf;
  ASSERT_TRUE(WaitFor([&] {
    try {
      tf = tf_buffer.lookupTransform(imav::frames::kWorld, imav::frames::kBase, o.header.stamp);
      return true;
    } catch (const tf2::TransformException&) {
      return false;
    }
  })) << "no tf world -> base_link";
  EXPECT_NEAR(tf.transform.translation.x, o.pose.pose.position.x, 1e-9);
  EXPECT_NEAR(tf.transform.translation.y, o.pose.pose.position.y, 1e-9);
  EXPECT_NEAR(tf.transform.rotation.z, o.pose.pose.orientation.z, 1e-9);

  // Bad input: a NaN IMU sample and a frame whose pose has a zero variance change nothing.
  const size_t odoms_before = odoms_.size();
  PublishImu(t + 0.005, std::numeric_limits<double>::quiet_NaN());
  imav_msgs::PnpFrame bad;
  bad.header.stamp.fromSec(t - 0.02);
  bad.estimates.push_back(Estimate("refined", true, kPosition));
  bad.estimates.back().base_in_world.covariance[0] = 0.0;
  frame_pub_.publish(bad);
  imav_msgs::FilterStatusConstPtr refused;
  ASSERT_TRUE(WaitFor([&] {
    for (const auto& s : statuses_) {
      if (std::abs(s->last_frame_stamp.toSec() - (t - 0.02)) < 1e-6) refused = s;
    }
    return refused != nullptr;
  }));
  EXPECT_NE(refused->message.find("variance"), std::string::npos) << refused->message;
  EXPECT_EQ(refused->state, imav_msgs::FilterStatus::RUNNING);
  PublishImu(t + 0.01);
  ASSERT_TRUE(WaitFor([&] { return odoms_.size() > odoms_before; }));
  EXPECT_NEAR(odoms_.back()->header.stamp.toSec(), t + 0.01, 1e-6);  // the NaN sample made no odometry
  EXPECT_TRUE(std::isfinite(odoms_.back()->pose.pose.position.x));
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "ekf_nodelet_rostest");
  return RUN_ALL_TESTS();
}
