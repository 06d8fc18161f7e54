// imav_driver/Safety: the SafetyGate (imav_driver/safety_gate.h) between the mission and the real
// driver, on the wall clock (a steady timer: it runs whatever ROS time does).
//   in:  autonomy/cmd_vel (Twist), autonomy/takeoff, autonomy/land (Empty): the mission's, remapped;
//        cmd_vel_manual (Twist): the pilot's, takes over; safety/reset_drone (Empty): a request
//        for ardrone/reset;
//        adapter/navdata (imav_msgs/Navdata), ardrone/image_raw + ardrone/camera_info (watchdog and
//        the calibration check), ekf/odom (the geofence).
//   out: cmd_vel, ardrone/takeoff, ardrone/land, ardrone/reset (the driver's); safety/state
//        (std_msgs/String, latched: "mode: reason", on every change).
//   ~release_manual (std_srvs/Trigger): hands control back to autonomy after a manual override.
//   ~reset (the module's): a new gate, which clears a latched failsafe.
// Parameters (private, read once): arena_file (required: the fence), rate (20 Hz), watchdog_s,
// hover_s, battery_floor, manual_timeout_s, land_repeat_s, fence_margin (SafetyOptions' defaults).
#include <geometry_msgs/Twist.h>
#include <imav_msgs/Navdata.h>
#include <nav_msgs/Odometry.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <std_msgs/Empty.h>
#include <std_msgs/String.h>
#include <std_srvs/Trigger.h>

#include <boost/make_shared.hpp>

#include "imav_common/names.h"
#include "imav_common/ros/module.h"
#include "imav_driver/ros/driver_names.h"
#include "imav_driver/safety_gate.h"

namespace imav::driver {

namespace {
Command FromTwist(const geometry_msgs::Twist& t) { return {t.linear.x, t.linear.y, t.linear.z, t.angular.z}; }
geometry_msgs::TwistPtr ToTwist(const Command& c) {
  auto t = boost::make_shared<geometry_msgs::Twist>();
  t->linear.x = c.x;
  t->linear.y = c.y;
  t->linear.z = c.z;
  t->angular.z = c.yaw;
  return t;
}
bool Finite(const Command& c) { return std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z) && std::isfinite(c.yaw); }
double Now() { return ros::WallTime::now().toSec(); }
}  // namespace

class SafetyNodelet : public Module {
  bool Setup(std::string* error) override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    SafetyOptions o;
    std::string arena_file;
    double rate = 20.0;
    pnh.param<std::string>("arena_file", arena_file, "");
    pnh.param("rate", rate, rate);
    pnh.param("watchdog_s", o.watchdog_s, o.watchdog_s);
    pnh.param("hover_s", o.hover_s, o.hover_s);
    pnh.param("battery_floor", o.battery_floor, o.battery_floor);
    pnh.param("manual_timeout_s", o.manual_timeout_s, o.manual_timeout_s);
    pnh.param("land_repeat_s", o.land_repeat_s, o.land_repeat_s);
    pnh.param("fence_margin", o.fence_margin, o.fence_margin);
    std::string bad = ValidateOptions(o);
    if (arena_file.empty()) bad = "arena_file is not set (imav_common/config/arena.yaml): it gives the geofence";
    if (!(rate >= 5.0 && rate <= 200.0)) bad = "rate must be in [5, 200] Hz";
    if (!bad.empty()) return *error = "~" + bad, false;
    Geofence fence;
    try {
      fence = GeofenceFromArena(LoadArena(arena_file), o.fence_margin);
    } catch (const std::exception& e) {
      return *error = e.what(), false;
    }
    options_ = o;
    fence_ = fence;
    NODELET_INFO("safety: fence [%.1f %.1f %.1f]-[%.1f %.1f %.1f] m, watchdog %.2f s then %.1f s hover, battery floor "
                 "%.0f %%, manual timeout %.2f s",
                 fence.min.x(), fence.min.y(), fence.min.z(), fence.max.x(), fence.max.y(), fence.max.z(), o.watchdog_s,
                 o.hover_s, o.battery_floor, o.manual_timeout_s);

    cmd_pub_ = nh.advertise<geometry_msgs::Twist>(imav::topics::kCmdVel, 10);
    takeoff_pub_ = nh.advertise<std_msgs::Empty>(imav::topics::kTakeoff, 1);
    land_pub_ = nh.advertise<std_msgs::Empty>(imav::topics::kLand, 1);
    reset_pub_ = nh.advertise<std_msgs::Empty>(imav::topics::kReset, 1);
    state_pub_ = nh.advertise<std_msgs::String>(topics::kSafetyState, 10, true);
    const auto hints = ros::TransportHints().tcpNoDelay();
    subs_.push_back(nh.subscribe(topics::kAutonomyCmdVel, 10, &SafetyNodelet::OnAutonomy, this, hints));
    subs_.push_back(nh.subscribe<std_msgs::Empty>(topics::kAutonomyTakeoff, 5, [this](const std_msgs::EmptyConstPtr&) {
      auto lock = Lock();
      if (!TakeInput(ros::Time::now())) return;
      if (gate_->Takeoff(Now())) {
        takeoff_pub_.publish(boost::make_shared<std_msgs::Empty>());
      } else {
        NODELET_WARN("%s", gate_->reason().c_str());
        ReportError(ros::Time::now(), "takeoff_refused", gate_->reason());
      }
      PublishState();
    }, nullptr, hints));
    subs_.push_back(nh.subscribe<std_msgs::Empty>(topics::kAutonomyLand, 5, [this](const std_msgs::EmptyConstPtr&) {
      auto lock = Lock();
      if (!TakeInput(ros::Time::now())) return;
      if (gate_->Land(Now())) land_pub_.publish(boost::make_shared<std_msgs::Empty>());
    }, nullptr, hints));
    subs_.push_back(nh.subscribe(topics::kManualCmdVel, 10, &SafetyNodelet::OnManual, this, hints));
    subs_.push_back(nh.subscribe<std_msgs::Empty>(topics::kResetRequest, 5, [this](const std_msgs::EmptyConstPtr&) {
      auto lock = Lock();
      if (!Accepting(ros::Time::now())) return;
      std::string message;
      if (gate_->Reset(Now(), &message)) {
        reset_pub_.publish(boost::make_shared<std_msgs::Empty>());
        NODELET_INFO("%s", message.c_str());
      } else {
        NODELET_WARN("%s", message.c_str());
        ReportError(ros::Time::now(), "reset_refused", message);
      }
    }, nullptr, hints));
    subs_.push_back(nh.subscribe(topics::kAdaptedNavdata, 50, &SafetyNodelet::OnNavdata, this, hints));
    subs_.push_back(nh.subscribe(kDriverImage, 5, &SafetyNodelet::OnImage, this));
    subs_.push_back(nh.subscribe(kDriverCameraInfo, 5, &SafetyNodelet::OnCameraInfo, this));
    subs_.push_back(nh.subscribe(imav::topics::kEkfOdom, 10, &SafetyNodelet::OnOdom, this));
    release_srv_ = pnh.advertiseService("release_manual", &SafetyNodelet::OnRelease, this);
    timer_ = nh.createSteadyTimer(ros::WallDuration(1.0 / rate), &SafetyNodelet::OnTimer, this);
    return true;
  }

  // At load and on ~reset: a new gate (a latched failsafe is cleared), the streams heard anew.
  bool Configure(std::string*) override {
    gate_ = std::make_unique<SafetyGate>(options_, fence_);
    have_info_ = checked_ = false;
    image_w_ = image_h_ = 0;
    last_state_.clear();
    return true;
  }

  void OnAutonomy(const geometry_msgs::TwistConstPtr& msg) {
    auto lock = Lock();
    if (!TakeInput(ros::Time::now())) return;
    const Command c = FromTwist(*msg);
    if (!Finite(c)) return Rejected(ros::Time::now(), "bad_command", "autonomy/cmd_vel is not finite");
    if (const auto out = gate_->Autonomy(Now(), c)) cmd_pub_.publish(ToTwist(*out));
    Produced(ros::Time::now());
  }

  void OnManual(const geometry_msgs::TwistConstPtr& msg) {
    auto lock = Lock();
    if (!Accepting(ros::Time::now())) return;
    Command c = FromTwist(*msg);
    if (!Finite(c)) {
      c = Command{};  // the pilot still has the drone: a broken stick reads as hover
      ReportError(ros::Time::now(), "bad_manual", "cmd_vel_manual is not finite: hovering");
    }
    const SafetyMode before = gate_->mode();
    cmd_pub_.publish(ToTwist(gate_->Manual(Now(), c)));
    if (before != SafetyMode::kManual) {
      NODELET_WARN("manual override: autonomy stopped until %s is called", release_srv_.getService().c_str());
      PublishState();
    }
  }

  bool OnRelease(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    auto lock = Lock();
    res.success = gate_->Release(&res.message);
    if (res.success) NODELET_INFO("%s", res.message.c_str());
    PublishState();
    return true;
  }

  void OnNavdata(const imav_msgs::NavdataConstPtr& msg) {
    auto lock = Lock();
    if (!Accepting(msg->header.stamp)) return;
    gate_->Navdata(Now(), msg->state, msg->batteryPercent);
  }

  void OnImage(const sensor_msgs::ImageConstPtr& msg) {
    auto lock = Lock();
    if (!Accepting(msg->header.stamp)) return;
    gate_->Image(Now());
    image_w_ = static_cast<int>(msg->width);
    image_h_ = static_cast<int>(msg->height);
    Check();
  }

  void OnCameraInfo(const sensor_msgs::CameraInfoConstPtr& msg) {
    auto lock = Lock();
    if (!Accepting(msg->header.stamp)) return;
    calibration_ = Calibration{static_cast<int>(msg->width), static_cast<int>(msg->height), msg->K[0], msg->K[4],
                               msg->K[2], msg->K[5]};
    have_info_ = true;
    Check();
  }

  void Check() {
    if (!have_info_ || image_w_ == 0) return;
    const std::string verdict = CheckCalibration(calibration_, image_w_, image_h_);
    if (verdict != calibration_verdict_ || !checked_) {
      if (verdict.empty()) {
        NODELET_INFO("camera calibration checked: fx %.2f fy %.2f cx %.2f cy %.2f for %dx%d images", calibration_.fx,
                     calibration_.fy, calibration_.cx, calibration_.cy, image_w_, image_h_);
      } else {
        NODELET_ERROR("camera calibration check FAILED (no take-off): %s", verdict.c_str());
        ReportError(ros::Time::now(), "bad_calibration", verdict);
      }
      calibration_verdict_ = verdict;
      checked_ = true;
    }
    gate_->Calibrated(verdict);
  }

  void OnOdom(const nav_msgs::OdometryConstPtr& msg) {
    auto lock = Lock();
    if (!Accepting(msg->header.stamp)) return;
    const auto& p = msg->pose.pose.position;
    gate_->Position(Now(), Eigen::Vector3d(p.x, p.y, p.z));
  }

  void OnTimer(const ros::SteadyTimerEvent&) {
    auto lock = Lock();
    if (!running()) return;
    const SafetyGate::Actions a = gate_->Tick(Now());
    if (a.command) cmd_pub_.publish(ToTwist(*a.command));
    if (a.land) land_pub_.publish(boost::make_shared<std_msgs::Empty>());
    PublishState();
  }

  void PublishState() {
    const std::string state = std::string(SafetyModeName(gate_->mode())) + ": " + gate_->reason();
    if (state == last_state_) return;
    if (gate_->mode() == SafetyMode::kFailsafe || gate_->mode() == SafetyMode::kHold) {
      NODELET_WARN("safety %s", state.c_str());
    } else {
      NODELET_INFO("safety %s", state.c_str());
    }
    last_state_ = state;
    auto m = boost::make_shared<std_msgs::String>();
    m->data = state;
    state_pub_.publish(m);
  }

  static constexpr const char* kDriverImage = "ardrone/image_raw";
  static constexpr const char* kDriverCameraInfo = "ardrone/camera_info";
  SafetyOptions options_;
  Geofence fence_;
  std::unique_ptr<SafetyGate> gate_;
  Calibration calibration_;
  bool have_info_ = false, checked_ = false;
  int image_w_ = 0, image_h_ = 0;
  std::string calibration_verdict_, last_state_;
  ros::Publisher cmd_pub_, takeoff_pub_, land_pub_, reset_pub_, state_pub_;
  std::vector<ros::Subscriber> subs_;
  ros::ServiceServer release_srv_;
  ros::SteadyTimer timer_;
};

}  // namespace imav::driver

PLUGINLIB_EXPORT_CLASS(imav::driver::SafetyNodelet, nodelet::Nodelet)
