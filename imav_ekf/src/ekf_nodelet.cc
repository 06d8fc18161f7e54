// imav_ekf/Ekf: the filter on the stack's topics.
//
// In:  ardrone/imu (sensor_msgs/Imu, base_link), pnp/frame (imav_msgs/PnpFrame: the estimate whose
//      method is ~pnp_method), ardrone/sonar_height (sensor_msgs/Range), ardrone/navdata.
// Out: ekf/odom (nav_msgs/Odometry, world -> base_link, twist in base_link) and tf odom ->
//      base_link after every IMU sample while RUNNING (nothing while UNINITIALISED or LOST);
//      tf world -> odom, static identity: the filter estimates the pose in world directly (PnP is
//      absolute), so odom is world (REP-105's tree, with no separate continuous odometry);
//      ekf/status (imav_msgs/FilterStatus) after EVERY pnp/frame with last_frame_stamp = its stamp
//      (the lockstep contract) and on every state change; ekf/innovations per update.
// Parameters: ~pnp_method, ~publish_tf (read once), ~auto_recover and the filter's (params_ros.h),
// reread on reset, through imav::ParamReader: all logged, a wrong type fails the module naming the
// parameter, unknown ones are warned about.
// A module (imav_common/ros/module.h). When the filter goes LOST the module FAILS (reported on
// modules/errors) and keeps publishing ekf/status for every frame, but fuses no pose until ~recover
// (RECOVERING): the next valid pose then re-initialises it, and the module runs again. With
// ~auto_recover (false by default; the mission requests recoveries) the next pose does so at once.
// Stopped, it drops its inputs; ~reset starts a fresh filter with the parameters as they are now.
// Test-only fault: from ~test_pose_jump_at (stack s, negative: never) ~test_pose_jump_frames poses
// (20) are shifted by ~test_pose_jump_m (3 m along world x) before fusion, as a PnP locked on a wrong
// solution would give them: the gate refuses them and the filter goes LOST by its own rule.

#include <imav_msgs/FilterInnovation.h>
#include <imav_msgs/FilterStatus.h>
#include <imav_msgs/Navdata.h>
#include <imav_msgs/PnpFrame.h>
#include <nav_msgs/Odometry.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/Range.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>

#include "imav_common/names.h"
#include "imav_common/ros/module.h"
#include "imav_common/tf_conversions.h"
#include "imav_ekf/filter.h"
#include "imav_ekf/ros/conversions.h"
#include "imav_ekf/ros/params_ros.h"

namespace imav::ekf {

class EkfNodelet : public Module {
  bool Setup(std::string* error) override {
    ros::NodeHandle& nh = getNodeHandle();
    ParamReader params(getPrivateNodeHandle(), BaseParameters());
    pnp_method_ = "refined";
    params.Get("pnp_method", &pnp_method_);
    params.Get("publish_tf", &publish_tf_);
    setup_parameters_ = params.Read();  // Configure reads the rest and judges the unread ones
    NODELET_INFO("%s set-up parameters: %s", getName().c_str(), params.Summary().c_str());
    if (!(*error = params.error()).empty()) return false;
    if (pnp_method_.empty()) return *error = "~pnp_method is empty", false;
    innovation_pub_ = nh.advertise<imav_msgs::FilterInnovation>(topics::kEkfInnovations, 100);
    if (publish_tf_) {
      geometry_msgs::TransformStamped world_to_odom;
      world_to_odom.header.frame_id = frames::kWorld;
      world_to_odom.child_frame_id = frames::kOdom;
      world_to_odom.transform = ToTransformMsg(Eigen::Isometry3d::Identity());
      static_tf_.sendTransform(world_to_odom);
    }
    // No lazy subscriptions: the estimator runs whether or not anyone listens.
    imu_sub_ = nh.subscribe(topics::kImu, 400, &EkfNodelet::OnImu, this, ros::TransportHints().tcpNoDelay());
    frame_sub_ = nh.subscribe(topics::kPnpFrame, 30, &EkfNodelet::OnFrame, this, ros::TransportHints().tcpNoDelay());
    sonar_sub_ = nh.subscribe(topics::kSonar, 50, &EkfNodelet::OnSonar, this, ros::TransportHints().tcpNoDelay());
    navdata_sub_ = nh.subscribe(topics::kNavdata, 50, &EkfNodelet::OnNavdata, this, ros::TransportHints().tcpNoDelay());
    // The outputs last: the master listing them tells the lockstep mission that this stage is
    // subscribed to all its inputs (docs/architecture.md, Lockstep).
    odom_pub_ = nh.advertise<nav_msgs::Odometry>(topics::kEkfOdom, 50);
    status_pub_ = nh.advertise<imav_msgs::FilterStatus>(topics::kEkfStatus, 50);
    return true;
  }

  bool Configure(std::string* error) override {
    ParamReader reader(getPrivateNodeHandle(), setup_parameters_);
    FilterParams params;
    const std::string invalid = ReadFilterParams(&reader, &params);
    auto_recover_ = false;
    jump_at_ = -1.0;
    jump_frames_ = 20;
    jump_m_ = 3.0;
    reader.Get("auto_recover", &auto_recover_);
    reader.Get("test_pose_jump_at", &jump_at_);
    reader.Get("test_pose_jump_frames", &jump_frames_);
    reader.Get("test_pose_jump_m", &jump_m_);
    *error = reader.Finish(getName()) + invalid;
    if (!error->empty()) return false;
    if (jump_at_ >= 0.0) {
      NODELET_WARN("TEST FAULT: %d poses from t = %.3f s shifted by %.2f m", jump_frames_, jump_at_, jump_m_);
    }
    ekf_ = std::make_unique<Ekf>(params);
    delays_ = params.delays;
    pose_params_ = params.pose;
    last_image_stamp_ = distrust_until_ = -1.0;
    distrust_sigma_ = 0.0;
    gyro_density2_ = params.imu.gyro_noise_density * params.imu.gyro_noise_density;
    imu_dt_ = 0.005;
    last_imu_t_ = 0.0;
    last_frame_stamp_ = 0.0;
    last_state_ = FilterState::kUninitialised;
    published_updates_ = {};
    jumped_ = 0;
    return true;
  }

  // ~recover: from a LOST filter, the next valid pose re-initialises it.
  ModuleState OnRecover(std::string* message) override {
    if (!ekf_ || ekf_->state() != FilterState::kLost) {
      *message = "the filter is not lost";
      return ModuleState::kRunning;
    }
    *message = "the next valid pose re-initialises the filter";
    return ModuleState::kRecovering;
  }

  void OnImu(const sensor_msgs::ImuConstPtr& msg) {
    auto lock = Lock();
    if (!TakeInput(msg->header.stamp)) return;
    if (!msg->header.frame_id.empty() && msg->header.frame_id != frames::kBase) {
      NODELET_WARN_THROTTLE(5.0, "refusing %s in frame '%s': the filter needs %s", topics::kImu,
                            msg->header.frame_id.c_str(), frames::kBase);
      Rejected(msg->header.stamp, "bad_frame", "IMU in frame '" + msg->header.frame_id + "'");
      return;
    }
    ImuSample s = FromImuMsg(*msg);
    s.t -= delays_.imu;
    const InputReport r = ekf_->AddImu(s);
    Log(topics::kImu, r);
    if (r.result != InputResult::kRefused) {
      if (last_imu_t_ > 0.0 && s.t > last_imu_t_) imu_dt_ = std::min(0.1, s.t - last_imu_t_);
      last_imu_t_ = s.t;
    }
    if (ekf_->state() == FilterState::kRunning && r.result != InputResult::kRefused) PublishEstimate();
    AfterInput();
  }

  void OnFrame(const imav_msgs::PnpFrameConstPtr& msg) {
    auto lock = Lock();
    if (!TakeInput(msg->header.stamp)) return;
    const double stamp = msg->header.stamp.toSec();
    std::string message;
    const imav_msgs::PnpEstimate* chosen = nullptr;
    for (const auto& e : msg->estimates) {
      if (e.method == pnp_method_) chosen = &e;
    }
    if (!chosen) {
      message = "frame has no estimate of method '" + pnp_method_ + "'";
      NODELET_WARN_THROTTLE(5.0, "%s: %s", topics::kPnpFrame, message.c_str());
    } else if (!chosen->ok) {
      message = "pnp " + pnp_method_ + ": " + chosen->status;
    } else if (state() == ModuleState::kFailed && !auto_recover_) {
      message = "lost: waiting for ~recover";
    } else {
      PoseMeasurement pose = FromPoseWithCovariance(chosen->base_in_world, stamp - delays_.pose, chosen->range_m);
      // After a gap in the images, the frames until the next keyframe may be stale (params.h).
      if (last_image_stamp_ > 0.0 && stamp - last_image_stamp_ > pose_params_.gap_s) {
        distrust_until_ = stamp + pose_params_.gap_distrust_s;
        distrust_sigma_ = stamp - last_image_stamp_;
      }
      if (stamp <= distrust_until_) pose.time_sigma = std::max(pose_params_.time_sigma, distrust_sigma_);
      if (jump_at_ >= 0.0 && stamp >= jump_at_ && jumped_ < jump_frames_) {
        pose.p.x() += jump_m_;
        ++jumped_;
      }
      const InputReport r = ekf_->AddPose(pose);
      Log(topics::kPnpFrame, r);
      message = r.message.empty() ? std::string(r.accepted ? "pose fused" : "pose gated out") : r.message;
    }
    last_frame_stamp_ = stamp;
    last_image_stamp_ = stamp;
    AfterInput();
    status_pub_.publish(ToStatus(*ekf_, Now(stamp), last_frame_stamp_, message));
    Produced(msg->header.stamp);
  }

  void OnSonar(const sensor_msgs::RangeConstPtr& msg) {
    auto lock = Lock();
    if (!TakeInput(msg->header.stamp)) return;
    if (std::isinf(msg->range)) return;  // REP-117: +-inf means no echo in range, not an error
    const InputReport r = ekf_->AddAltitude({msg->header.stamp.toSec() - delays_.altitude, msg->range});
    Log(topics::kSonar, r);
    AfterInput();
  }

  void OnNavdata(const imav_msgs::NavdataConstPtr& msg) {
    auto lock = Lock();
    if (!TakeInput(msg->header.stamp)) return;
    VelocityMeasurement v = FromNavdata(*msg);
    v.t -= delays_.velocity;
    const InputReport r = ekf_->AddVelocity(v);
    Log(topics::kNavdata, r);
    AfterInput();
  }

  // Throttled, per topic: anything a measurement did other than being applied or queued.
  void Log(const char* topic, const InputReport& r) {
    switch (r.result) {
      case InputResult::kApplied:
      case InputResult::kQueued: return;
      case InputResult::kInitialised: NODELET_INFO("%s", r.message.c_str()); return;
      case InputResult::kReset: NODELET_WARN("%s", r.message.c_str()); return;
      case InputResult::kDropped:
        NODELET_WARN_THROTTLE(2.0, "%s dropped: %s", topic, r.message.c_str());
        return;
      case InputResult::kRefused:
        NODELET_WARN_THROTTLE(2.0, "%s refused: %s", topic, r.message.c_str());
        return;
    }
  }

  void PublishEstimate() {
    const Estimate e = ekf_->estimate();
    auto odom = boost::make_shared<nav_msgs::Odometry>(ToOdometry(e, gyro_density2_ / imu_dt_));
    if (publish_tf_) {
      geometry_msgs::TransformStamped odom_to_base;
      odom_to_base.header.stamp = odom->header.stamp;
      odom_to_base.header.frame_id = frames::kOdom;
      odom_to_base.child_frame_id = frames::kBase;
      odom_to_base.transform.translation.x = odom->pose.pose.position.x;
      odom_to_base.transform.translation.y = odom->pose.pose.position.y;
      odom_to_base.transform.translation.z = odom->pose.pose.position.z;
      odom_to_base.transform.rotation = odom->pose.pose.orientation;
      tf_.sendTransform(odom_to_base);
    }
    odom_pub_.publish(odom);
    Produced(odom->header.stamp);
  }

  // State changes go to ekf/status (and the log) at once; new updates to ekf/innovations.
  void AfterInput() {
    const FilterCounters c = ekf_->counters();
    for (int i = 0; i < kNumInputs; ++i) {
      const uint32_t n = c.updates.accepted[i] + c.updates.rejected[i];
      if (n != published_updates_[i] && c.updates.last[i].used) {
        innovation_pub_.publish(ToInnovation(static_cast<Input>(i), c.updates.last[i], c.updates.last_stamp[i]));
      }
      published_updates_[i] = n;
    }
    if (ekf_->state() != last_state_) {
      last_state_ = ekf_->state();
      if (last_state_ == FilterState::kLost) {
        NODELET_WARN("%s", ekf_->state_reason().c_str());
        if (state() != ModuleState::kFailed) Fail("lost", ekf_->state_reason());
      } else if (last_state_ == FilterState::kRunning &&
                 (state() == ModuleState::kRecovering || state() == ModuleState::kFailed)) {
        Recovered("re-initialised: " + ekf_->state_reason());
      }
      status_pub_.publish(ToStatus(*ekf_, Now(last_imu_t_), last_frame_stamp_, ekf_->state_reason()));
    }
  }

  double Now(double fallback) const { return last_imu_t_ > 0.0 ? last_imu_t_ : fallback; }

  std::unique_ptr<Ekf> ekf_;
  std::vector<std::string> setup_parameters_;
  std::string pnp_method_;
  bool publish_tf_ = true;
  bool auto_recover_ = false;
  InputDelays delays_;
  PoseInput pose_params_;
  double last_image_stamp_ = -1.0, distrust_until_ = -1.0, distrust_sigma_ = 0.0;
  double jump_at_ = -1.0, jump_m_ = 3.0;
  int jump_frames_ = 20, jumped_ = 0;
  double gyro_density2_ = 0.0;
  double imu_dt_ = 0.005;
  double last_imu_t_ = 0.0;
  double last_frame_stamp_ = 0.0;
  FilterState last_state_ = FilterState::kUninitialised;
  std::array<uint32_t, kNumInputs> published_updates_{};
  ros::Publisher odom_pub_, status_pub_, innovation_pub_;
  ros::Subscriber imu_sub_, frame_sub_, sonar_sub_, navdata_sub_;
  tf2_ros::TransformBroadcaster tf_;
  tf2_ros::StaticTransformBroadcaster static_tf_;
};

}  // namespace imav::ekf

PLUGINLIB_EXPORT_CLASS(imav::ekf::EkfNodelet, nodelet::Nodelet)
