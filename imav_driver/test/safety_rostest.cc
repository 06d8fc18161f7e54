// The Safety nodelet between synthetic driver streams and the topics the driver obeys.
#include <geometry_msgs/Twist.h>
#include <imav_msgs/Navdata.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <std_msgs/Empty.h>
#include <std_msgs/String.h>
#include <std_srvs/Trigger.h>

#include <gtest/gtest.h>

#include <atomic>
#include <functional>
#include <mutex>

namespace {

constexpr uint8_t kLanded = 2, kFlying = 3;

class SafetyTest : public ::testing::Test {
 protected:
  void SetUp() override {
    navdata_pub_ = nh_.advertise<imav_msgs::Navdata>("adapter/navdata", 10);
    image_pub_ = nh_.advertise<sensor_msgs::Image>("ardrone/image_raw", 2);
    info_pub_ = nh_.advertise<sensor_msgs::CameraInfo>("ardrone/camera_info", 2);
    odom_pub_ = nh_.advertise<nav_msgs::Odometry>("ekf/odom", 10);
    auto_cmd_ = nh_.advertise<geometry_msgs::Twist>("autonomy/cmd_vel", 10);
    auto_takeoff_ = nh_.advertise<std_msgs::Empty>("autonomy/takeoff", 1);
    manual_ = nh_.advertise<geometry_msgs::Twist>("cmd_vel_manual", 10);
    reset_request_ = nh_.advertise<std_msgs::Empty>("safety/reset_drone", 1);
    subs_.push_back(nh_.subscribe<geometry_msgs::Twist>("cmd_vel", 100, [this](const geometry_msgs::TwistConstPtr& m) {
      std::lock_guard<std::mutex> l(mutex_);
      last_cmd_ = *m;
      ++cmds_;
    }));
    subs_.push_back(nh_.subscribe<std_msgs::Empty>("ardrone/takeoff", 10, [this](const std_msgs::EmptyConstPtr&) { ++takeoffs_; }));
    subs_.push_back(nh_.subscribe<std_msgs::Empty>("ardrone/land", 10, [this](const std_msgs::EmptyConstPtr&) { ++lands_; }));
    subs_.push_back(nh_.subscribe<std_msgs::Empty>("ardrone/reset", 10, [this](const std_msgs::EmptyConstPtr&) { ++resets_; }));
    subs_.push_back(nh_.subscribe<std_msgs::String>("safety/state", 10, [this](const std_msgs::StringConstPtr& m) {
      std::lock_guard<std::mutex> l(mutex_);
      state_ = m->data;
    }));
    image_.width = 640;
    image_.height = 360;
    image_.encoding = "rgb8";
    image_.step = 640 * 3;
    image_.data.resize(image_.step * image_.height);
    SetInfo(640, 360);
    spinner_.start();
    // The streams, at 20 Hz, as the driver would send them.
    stream_ = nh_.createWallTimer(ros::WallDuration(0.05), [this](const ros::WallTimerEvent&) {
      imav_msgs::Navdata n;
      n.header.stamp = ros::Time::now();
      n.state = state_code_;
      n.batteryPercent = battery_;
      navdata_pub_.publish(n);
      if (images_) {
        image_.header.stamp = n.header.stamp;
        image_pub_.publish(image_);
        sensor_msgs::CameraInfo info;
        {
          std::lock_guard<std::mutex> l(mutex_);
          info = info_;
        }
        info.header.stamp = n.header.stamp;
        info_pub_.publish(info);
      }
    });
    ASSERT_TRUE(WaitFor([&] { return auto_cmd_.getNumSubscribers() > 0 && manual_.getNumSubscribers() > 0 &&
                                     auto_takeoff_.getNumSubscribers() > 0 && reset_request_.getNumSubscribers() > 0 &&
                                     odom_pub_.getNumSubscribers() > 0 && subs_[4].getNumPublishers() > 0; }, 10.0));
  }

  void SetInfo(int w, int h) {
    std::lock_guard<std::mutex> l(mutex_);
    info_ = sensor_msgs::CameraInfo();
    info_.width = w;
    info_.height = h;
    info_.K = {564.45, 0, 324.24, 0, 562.40, 194.37, 0, 0, 1};
  }
  std::string State() {
    std::lock_guard<std::mutex> l(mutex_);
    return state_;
  }
  bool WaitFor(const std::function<bool()>& done, double seconds) {
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(seconds);
    while (ros::ok() && ros::WallTime::now() < end && !done()) ros::WallDuration(0.01).sleep();
    return done();
  }
  void Odom(double x) {
    nav_msgs::Odometry o;
    o.header.stamp = ros::Time::now();
    o.pose.pose.position.x = x;
    o.pose.pose.position.z = 1.0;
    o.pose.pose.orientation.w = 1.0;
    odom_pub_.publish(o);
  }
  geometry_msgs::Twist Forward(double x) {
    geometry_msgs::Twist t;
    t.linear.x = x;
    return t;
  }
  double LastCmdX() {
    std::lock_guard<std::mutex> l(mutex_);
    return last_cmd_.linear.x;
  }
  bool Release() {
    std_srvs::Trigger srv;
    return ros::service::call("/safety/release_manual", srv) && srv.response.success;
  }
  // Lands the drone; the failsafe stays latched (no take-off) until the gate's ~reset.
  void Reground() {
    state_code_ = kLanded;
    battery_ = 80.0f;
    images_ = true;
    Odom(0.0);
    ros::WallDuration(0.3).sleep();
    const int takeoffs = takeoffs_;
    auto_takeoff_.publish(std_msgs::Empty());
    ros::WallDuration(0.3).sleep();
    EXPECT_EQ(takeoffs_, takeoffs);
    EXPECT_EQ(State().rfind("failsafe", 0), 0u) << State();
    std_srvs::Trigger srv;
    ASSERT_TRUE(ros::service::call("/safety/reset", srv) && srv.response.success) << srv.response.message;
    ASSERT_TRUE(WaitFor([&] { return State().rfind("autonomous", 0) == 0; }, 3.0)) << State();
    ros::WallDuration(0.3).sleep();  // the calibration checked again on the next frames
  }

  ros::NodeHandle nh_;
  ros::AsyncSpinner spinner_{2};
  ros::Publisher navdata_pub_, image_pub_, info_pub_, odom_pub_, auto_cmd_, auto_takeoff_, manual_, reset_request_;
  std::vector<ros::Subscriber> subs_;
  ros::WallTimer stream_;
  sensor_msgs::Image image_;
  std::mutex mutex_;
  sensor_msgs::CameraInfo info_;
  geometry_msgs::Twist last_cmd_;
  std::string state_;
  std::atomic<int> cmds_{0}, takeoffs_{0}, lands_{0}, resets_{0};
  std::atomic<uint8_t> state_code_{kLanded};
  std::atomic<float> battery_{80.0f};
  std::atomic<bool> images_{true};
};

TEST_F(SafetyTest, EveryRuleOnTheWire) {
  // Calibration: camera_info for another size than the stream's refuses the take-off.
  SetInfo(1280, 720);
  ros::WallDuration(0.3).sleep();
  auto_takeoff_.publish(std_msgs::Empty());
  ros::WallDuration(0.3).sleep();
  EXPECT_EQ(takeoffs_, 0);
  EXPECT_NE(State().find("1280x720 images, the stream's are 640x360"), std::string::npos) << State();
  SetInfo(640, 360);
  ros::WallDuration(0.3).sleep();
  auto_takeoff_.publish(std_msgs::Empty());  // no estimate yet
  ros::WallDuration(0.3).sleep();
  EXPECT_EQ(takeoffs_, 0);
  EXPECT_NE(State().find("no estimate"), std::string::npos) << State();
  Odom(0.0);
  ros::WallDuration(0.2).sleep();
  auto_takeoff_.publish(std_msgs::Empty());
  ASSERT_TRUE(WaitFor([&] { return takeoffs_ == 1; }, 2.0));

  // Reset: refused in flight, passed on the ground.
  state_code_ = kFlying;
  ros::WallDuration(0.2).sleep();
  reset_request_.publish(std_msgs::Empty());
  ros::WallDuration(0.3).sleep();
  EXPECT_EQ(resets_, 0);
  // Autonomy passes in flight.
  auto_cmd_.publish(Forward(0.4));
  ASSERT_TRUE(WaitFor([&] { return LastCmdX() == 0.4; }, 2.0));

  // Manual override: the pilot's command passes, autonomy's are dropped until the release.
  manual_.publish(Forward(-0.2));
  ASSERT_TRUE(WaitFor([&] { return LastCmdX() == -0.2 && State().rfind("manual", 0) == 0; }, 2.0)) << State();
  auto_cmd_.publish(Forward(0.4));
  ros::WallDuration(0.2).sleep();
  EXPECT_NE(LastCmdX(), 0.4);
  EXPECT_TRUE(Release());
  EXPECT_FALSE(Release());  // released already
  auto_cmd_.publish(Forward(0.3));
  ASSERT_TRUE(WaitFor([&] { return LastCmdX() == 0.3; }, 2.0));

  // Geofence: the estimate 5 m behind the take-off point: stop and land.
  int lands = lands_;
  Odom(-5.0);
  ASSERT_TRUE(WaitFor([&] { return lands_ > lands && State().rfind("failsafe: geofence", 0) == 0; }, 2.0)) << State();
  EXPECT_EQ(LastCmdX(), 0.0);
  auto_cmd_.publish(Forward(0.4));
  ros::WallDuration(0.2).sleep();
  EXPECT_EQ(LastCmdX(), 0.0);
  Reground();
  reset_request_.publish(std_msgs::Empty());  // on the ground now
  ASSERT_TRUE(WaitFor([&] { return resets_ == 1; }, 2.0));

  // Battery floor.
  state_code_ = kFlying;
  battery_ = 12.0f;
  lands = lands_;
  ASSERT_TRUE(WaitFor([&] { return lands_ > lands && State().rfind("failsafe: battery", 0) == 0; }, 2.0)) << State();
  Reground();

  // Watchdog: the images stop: hover (hold), then land after hover_s (0.6 s).
  state_code_ = kFlying;
  ros::WallDuration(0.2).sleep();
  lands = lands_;
  images_ = false;
  const ros::WallTime stopped = ros::WallTime::now();
  ASSERT_TRUE(WaitFor([&] { return State().rfind("hold: watchdog: no image", 0) == 0; }, 2.0)) << State();
  EXPECT_EQ(LastCmdX(), 0.0);
  EXPECT_EQ(lands_, lands);
  ASSERT_TRUE(WaitFor([&] { return lands_ > lands; }, 3.0)) << State();
  const double after = (ros::WallTime::now() - stopped).toSec();
  EXPECT_GT(after, 0.3 + 0.6 - 0.05);  // watchdog, then the hover
  EXPECT_LT(after, 0.3 + 0.6 + 0.5);   // a few timer periods of slack on a loaded machine
  EXPECT_EQ(resets_, 1);               // never in flight
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "safety_check");
  return RUN_ALL_TESTS();
}
