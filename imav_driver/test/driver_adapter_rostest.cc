// The adapter nodelet between a publisher of the driver's navdata and the stack's subscribers.
#include <ardrone_autonomy/Navdata.h>
#include <imav_msgs/ModuleError.h>
#include <imav_msgs/Navdata.h>
#include <ros/ros.h>
#include <sensor_msgs/Range.h>

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace {

template <class T>
struct Inbox {
  std::vector<T> got;
  void On(const boost::shared_ptr<const T>& m) { got.push_back(*m); }
};

bool WaitFor(const std::function<bool()>& done, double seconds) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(seconds);
  while (ros::ok() && ros::WallTime::now() < end) {
    ros::spinOnce();
    if (done()) return true;
    ros::WallDuration(0.01).sleep();
  }
  return done();
}

TEST(DriverAdapter, ConvertsTheDriversNavdataAndRefusesBadOnes) {
  ros::NodeHandle nh;
  Inbox<imav_msgs::Navdata> navdata;
  Inbox<sensor_msgs::Range> sonar;
  Inbox<imav_msgs::ModuleError> errors;
  ros::Subscriber a = nh.subscribe("adapter/navdata", 10, &Inbox<imav_msgs::Navdata>::On, &navdata);
  ros::Subscriber b = nh.subscribe("ardrone/sonar_height", 10, &Inbox<sensor_msgs::Range>::On, &sonar);
  ros::Subscriber c = nh.subscribe("modules/errors", 10, &Inbox<imav_msgs::ModuleError>::On, &errors);
  ros::Publisher pub = nh.advertise<ardrone_autonomy::Navdata>("ardrone/navdata", 10);
  ASSERT_TRUE(WaitFor([&] { return pub.getNumSubscribers() > 0 && a.getNumPublishers() > 0 &&
                                   b.getNumPublishers() > 0 && c.getNumPublishers() > 0; }, 10.0));
  ardrone_autonomy::Navdata m;
  m.header.stamp = ros::Time(100.5);
  m.header.frame_id = "ardrone_base_link";
  m.state = 3;  // flying
  m.batteryPercent = 64.0f;
  m.rotZ = -90.0f;
  m.altd = 1500;
  m.vx = 300.0f;
  m.az = 1.0f;
  m.tags_count = 0;
  pub.publish(m);
  ASSERT_TRUE(WaitFor([&] { return !navdata.got.empty() && !sonar.got.empty(); }, 5.0));
  EXPECT_EQ(navdata.got[0].header.stamp, m.header.stamp);
  EXPECT_EQ(navdata.got[0].state, 3);
  EXPECT_EQ(navdata.got[0].vx, 300.0f);
  EXPECT_EQ(navdata.got[0].rotZ, -90.0f);
  EXPECT_EQ(navdata.got[0].altd, 1500);
  EXPECT_FLOAT_EQ(sonar.got[0].range, 1.5f);
  EXPECT_EQ(sonar.got[0].radiation_type, sensor_msgs::Range::ULTRASOUND);
  EXPECT_EQ(sonar.got[0].header.stamp, m.header.stamp);

  m.header.stamp = ros::Time(100.6);
  m.vx = std::nanf("");
  pub.publish(m);
  ASSERT_TRUE(WaitFor([&] { return !errors.got.empty(); }, 5.0));
  EXPECT_EQ(errors.got[0].code, "bad_navdata");
  EXPECT_NE(errors.got[0].text.find("vx"), std::string::npos) << errors.got[0].text;
  ros::WallDuration(0.3).sleep();
  ros::spinOnce();
  EXPECT_EQ(navdata.got.size(), 1u);  // the bad one never passed
  EXPECT_EQ(sonar.got.size(), 1u);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "driver_adapter_check");
  return RUN_ALL_TESTS();
}
