// imav_driver/DriverAdapter: the real driver's navdata into the stack. Subscribes ardrone/navdata
// (ardrone_autonomy/Navdata, the driver's own type, so its md5sum matches a running driver's) and
// publishes what the EKF and the mission consume: adapter/navdata (imav_msgs/Navdata, same units)
// and, with ~altitude_from_altd (true), ardrone/sonar_height (sensor_msgs/Range, m) from altd, as
// the driver has no sonar topic. Stamps are the driver's (the moment it published). Bad navdata is
// refused with a reason on modules/errors and never passed on.
//
// Parameters (private, read once): altitude_from_altd (true), min_altitude (0.2 m), max_altitude
// (3.0 m), max_speed (15 m/s): see imav_driver/navdata_adapter.h.
#include <ardrone_autonomy/Navdata.h>
#include <imav_msgs/Navdata.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/Range.h>

#include <boost/make_shared.hpp>

#include "imav_common/names.h"
#include "imav_common/ros/module.h"
#include "imav_driver/navdata_adapter.h"
#include "imav_driver/ros/driver_names.h"

namespace imav::driver {

class DriverAdapterNodelet : public Module {
  bool Setup(std::string* error) override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    pnh.param("altitude_from_altd", altitude_from_altd_, true);
    pnh.param("min_altitude", options_.min_altitude_m, options_.min_altitude_m);
    pnh.param("max_altitude", options_.max_altitude_m, options_.max_altitude_m);
    pnh.param("max_speed", options_.max_speed_m_s, options_.max_speed_m_s);
    const std::string bad = ValidateOptions(options_);
    if (!bad.empty()) return *error = "~" + bad, false;
    navdata_pub_ = nh.advertise<imav_msgs::Navdata>(topics::kAdaptedNavdata, 50);
    if (altitude_from_altd_) sonar_pub_ = nh.advertise<sensor_msgs::Range>(imav::topics::kSonar, 50);
    sub_ = nh.subscribe(topics::kDriverNavdata, 50, &DriverAdapterNodelet::OnNavdata, this,
                        ros::TransportHints().tcpNoDelay());
    NODELET_INFO("driver navdata %s -> %s%s; altitude range %.2f-%.2f m", sub_.getTopic().c_str(),
                 navdata_pub_.getTopic().c_str(), altitude_from_altd_ ? (" and " + sonar_pub_.getTopic()).c_str() : "",
                 options_.min_altitude_m, options_.max_altitude_m);
    return true;
  }

  bool Configure(std::string*) override { return true; }

  void OnNavdata(const ardrone_autonomy::NavdataConstPtr& m) {
    auto lock = Lock();
    if (!TakeInput(m->header.stamp)) return;
    DriverNavdata in;
    in.state = m->state;
    in.battery_percent = m->batteryPercent;
    in.rot_x_deg = m->rotX;
    in.rot_y_deg = m->rotY;
    in.rot_z_deg = m->rotZ;
    in.altd_mm = m->altd;
    in.vx_mm_s = m->vx;
    in.vy_mm_s = m->vy;
    in.vz_mm_s = m->vz;
    in.ax_g = m->ax;
    in.ay_g = m->ay;
    in.az_g = m->az;
    StackNavdata out;
    std::string error;
    if (!AdaptNavdata(in, options_, &out, &error)) {
      NODELET_WARN_THROTTLE(1.0, "refusing %s: %s", sub_.getTopic().c_str(), error.c_str());
      Rejected(m->header.stamp, "bad_navdata", error);
      return;
    }
    auto n = boost::make_shared<imav_msgs::Navdata>();
    n->header = m->header;
    n->state = out.state;
    n->batteryPercent = out.battery_percent;
    n->rotX = out.rot_x_deg;
    n->rotY = out.rot_y_deg;
    n->rotZ = out.rot_z_deg;
    n->altd = out.altd_mm;
    n->vx = out.vx_mm_s;
    n->vy = out.vy_mm_s;
    n->vz = out.vz_mm_s;
    n->ax = out.ax_g;
    n->ay = out.ay_g;
    n->az = out.az_g;
    navdata_pub_.publish(n);
    if (altitude_from_altd_) {
      auto r = boost::make_shared<sensor_msgs::Range>();
      r->header = m->header;
      r->radiation_type = sensor_msgs::Range::ULTRASOUND;
      r->field_of_view = 0.44f;  // rad: the AR.Drone's ultrasound cone, about 25 deg
      r->min_range = static_cast<float>(options_.min_altitude_m);
      r->max_range = static_cast<float>(options_.max_altitude_m);
      r->range = static_cast<float>(out.altitude_m);
      sonar_pub_.publish(r);
    }
    Produced(m->header.stamp);
  }

  bool altitude_from_altd_ = true;
  AdapterOptions options_;
  ros::Publisher navdata_pub_, sonar_pub_;
  ros::Subscriber sub_;
};

}  // namespace imav::driver

PLUGINLIB_EXPORT_CLASS(imav::driver::DriverAdapterNodelet, nodelet::Nodelet)
