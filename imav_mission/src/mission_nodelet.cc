// imav_mission/Mission: flies the IMAV mission (state machine + position controller) and answers
// the simulator's lockstep handshake.
//
// Lockstep (docs/architecture.md): on sim/tick the mission computes the cmd_vel of that control
// period and returns the tick on sim/ack, once the period's data have gone through the pipeline, so
// that what the mission sees never depends on thread timing. A tick with an image waits until its
// frame has been processed: ekf/status reporting a last_frame_stamp within the tick's period, i.e.
// after the previous tick (pose_source ekf), or detector/landmarks for it (pose_source
// ground_truth). A tick without an image (camera cut) is answered after the callbacks already queued
// on the manager's single worker thread (the EKF's handling of the period's IMU, hence its odometry,
// came before the tick). Time is the tick's stamp; nothing reads ros::Time::now() for the algorithm.
// The simulator starts once sim/tick has a subscriber, so the mission subscribes only when the
// pipeline's nodelets have advertised their per-frame outputs (the master lists them), which each
// stage does last in its set-up: then every stage is subscribed to its inputs, no early frame is
// lost, and a seed repeats its flight bit for bit whatever the loading order.
//
// Parameters (private, read once): arena_file, mission_file (required); result_file (""=none);
// pose_source (ekf | ground_truth); entry ("" = the mission file's choice; window | door);
// max_tilt_deg (12), max_vz (0.7), max_yaw_rate_deg (100): the drone's limits, as the simulator's;
// lockstep (true); exit_when_done (true: ros::requestShutdown when the mission ends);
// pipeline_wait_s (20, wall seconds to wait for the pipeline's nodelets, see below);
// stall_timeout_s (30, wall seconds without a tick: the mission ends as "simulator_stalled").
#include <imav_msgs/Collision.h>
#include <imav_msgs/SimTick.h>
#include <nodelet/nodelet.h>
#include <ros/callback_queue_interface.h>
#include <ros/ros.h>
#include <std_msgs/Empty.h>

#include <boost/make_shared.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <memory>
#include <pluginlib/class_list_macros.hpp>
#include <ros/master.h>
#include <vector>

#include "imav_common/names.h"
#include "imav_mission/mission_messages.h"
#include "imav_mission/result.h"

namespace imav::mission {

// A function run as a callback of a queue, after the callbacks already queued there.
class QueuedCall : public ros::CallbackInterface {
 public:
  explicit QueuedCall(std::function<void()> f) : f_(std::move(f)) {}
  CallResult call() override {
    f_();
    return Success;
  }

 private:
  std::function<void()> f_;
};

class MissionNodelet : public nodelet::Nodelet {
 public:
  // A deferred answer must not run once the nodelet is gone (removeByID waits for one being called).
  ~MissionNodelet() override {
    if (queue_) queue_->removeByID(QueueId());
  }

 private:
  uint64_t QueueId() const { return reinterpret_cast<uint64_t>(this); }

  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    queue_ = nh.getCallbackQueue();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    std::string arena_file, mission_file, entry;
    double max_tilt_deg = 12.0, max_yaw_rate_deg = 100.0;
    pnh.param<std::string>("arena_file", arena_file, "");
    pnh.param<std::string>("mission_file", mission_file, "");
    pnh.param<std::string>("result_file", result_file_, "");
    pnh.param<std::string>("pose_source", pose_source_, "ekf");
    pnh.param<std::string>("entry", entry, "");
    pnh.param("max_tilt_deg", max_tilt_deg, max_tilt_deg);
    pnh.param("max_vz", limits_.max_vz, limits_.max_vz);
    pnh.param("max_yaw_rate_deg", max_yaw_rate_deg, max_yaw_rate_deg);
    pnh.param("lockstep", lockstep_, true);
    pnh.param("exit_when_done", exit_when_done_, true);
    pnh.param("stall_timeout_s", stall_timeout_s_, 30.0);
    pnh.param("pipeline_wait_s", pipeline_wait_s_, 20.0);
    limits_.max_tilt = max_tilt_deg * M_PI / 180.0;
    limits_.max_yaw_rate = max_yaw_rate_deg * M_PI / 180.0;

    std::string bad;
    if (arena_file.empty()) bad = "~arena_file is not set (imav_common/config/arena.yaml)";
    else if (mission_file.empty()) bad = "~mission_file is not set (imav_mission/config/mission.yaml)";
    else if (pose_source_ != "ekf" && pose_source_ != "ground_truth") bad = "~pose_source must be ekf or ground_truth, got '" + pose_source_ + "'";
    else if (!entry.empty() && entry != "window" && entry != "door") bad = "~entry must be window, door or empty, got '" + entry + "'";
    else if (!(stall_timeout_s_ > 0.0)) bad = "~stall_timeout_s must be > 0";
    else if (!(pipeline_wait_s_ >= 0.0)) bad = "~pipeline_wait_s must be >= 0";
    else bad = ValidateLimits(limits_);
    if (!bad.empty()) {
      NODELET_FATAL("mission refuses to start: %s", bad.c_str());
      return;
    }
    try {
      arena_ = LoadArena(arena_file);
      MissionSpec spec = LoadMissionSpec(mission_file, arena_);
      if (!entry.empty()) spec.preferred_entry = entry;
      bad = ValidateGains(spec.gains);
      if (!bad.empty()) throw MissionSpecError(bad);
      machine_ = std::make_unique<StateMachine>(spec, arena_, limits_);
      NODELET_INFO("mission from %s: %zu behaviours, preferred entry %s, pose_source %s, lockstep %s; limits: "
                   "tilt %.1f deg, vz %.2f m/s, yaw rate %.0f deg/s; result to '%s'",
                   mission_file.c_str(), spec.behaviours.size(), spec.preferred_entry.c_str(), pose_source_.c_str(),
                   lockstep_ ? "on" : "off", max_tilt_deg, limits_.max_vz, max_yaw_rate_deg, result_file_.c_str());
    } catch (const std::exception& e) {
      NODELET_FATAL("mission refuses to start: %s", e.what());
      return;
    }
    if (pose_source_ == "ground_truth") {
      NODELET_WARN("**************************************************************************");
      NODELET_WARN("pose_source = ground_truth: the mission FLIES ON THE SIMULATOR'S TRUE POSE.");
      NODELET_WARN("For benchmarks and debugging only; nothing learnt here holds for the EKF.");
      NODELET_WARN("**************************************************************************");
    }

    cmd_pub_ = nh.advertise<geometry_msgs::Twist>(topics::kCmdVel, 10);
    takeoff_pub_ = nh.advertise<std_msgs::Empty>(topics::kTakeoff, 1);
    land_pub_ = nh.advertise<std_msgs::Empty>(topics::kLand, 1);
    state_pub_ = nh.advertise<imav_msgs::MissionState>(topics::kMissionState, 10, true);
    ack_pub_ = nh.advertise<imav_msgs::SimTick>(topics::kSimAck, 10);

    gt_sub_ = nh.subscribe(topics::kGroundTruth, 10, &MissionNodelet::OnGroundTruth, this);
    landmarks_sub_ = nh.subscribe(topics::kLandmarks, 10, &MissionNodelet::OnLandmarks, this);
    navdata_sub_ = nh.subscribe(topics::kNavdata, 10, &MissionNodelet::OnNavdata, this);
    collision_sub_ = nh.subscribe(topics::kCollision, 10, &MissionNodelet::OnCollision, this);
    if (pose_source_ == "ekf") {
      odom_sub_ = nh.subscribe(topics::kEkfOdom, 10, &MissionNodelet::OnEkfOdom, this);
      status_sub_ = nh.subscribe(topics::kEkfStatus, 10, &MissionNodelet::OnEkfStatus, this);
    }
    watchdog_ = nh.createWallTimer(ros::WallDuration(1.0), &MissionNodelet::OnWatchdog, this);
    pipeline_topics_ = {topics::kLandmarks};
    if (pose_source_ == "ekf") pipeline_topics_ = {topics::kLandmarks, topics::kPnpFrame, topics::kEkfStatus, topics::kEkfOdom};
    init_wall_ = ros::WallTime::now();
    pipeline_timer_ = nh.createWallTimer(ros::WallDuration(0.05), &MissionNodelet::OnPipelineCheck, this);
  }

  // Subscribes to sim/tick once every pipeline output is advertised (or after pipeline_wait_s).
  void OnPipelineCheck(const ros::WallTimerEvent&) {
    if (tick_sub_) return;
    ros::master::V_TopicInfo advertised;
    ros::master::getTopics(advertised);
    std::string missing;
    for (const std::string& name : pipeline_topics_) {
      const std::string resolved = getNodeHandle().resolveName(name);
      bool found = false;
      for (const auto& info : advertised) found = found || info.name == resolved;
      if (!found) missing += " " + resolved;
    }
    const bool late = (ros::WallTime::now() - init_wall_).toSec() > pipeline_wait_s_;
    if (!missing.empty() && !late) return;
    if (!missing.empty()) {
      NODELET_WARN("the pipeline is incomplete after %.0f s (nobody advertises%s): starting anyway, answering "
                   "every tick at once (NOT lockstep: the flight will not repeat for a seed)",
                   pipeline_wait_s_, missing.c_str());
      wait_for_frames_ = false;
    } else {
      NODELET_INFO("pipeline ready: subscribing to %s, the simulator starts", topics::kSimTick);
    }
    pipeline_timer_.stop();
    tick_sub_ = getNodeHandle().subscribe(topics::kSimTick, 10, &MissionNodelet::OnTick, this);
  }

  void OnTick(const imav_msgs::SimTickConstPtr& tick) {
    if (!machine_) return;
    if (finished_) {  // keep the simulator going until the launch is taken down
      if (lockstep_) ack_pub_.publish(tick);
      return;
    }
    if (pending_) Answer();  // the simulator timed out waiting for the previous tick's answer: answer it now
    pending_ = tick;
    period_start_ = last_tick_;
    last_tick_ = tick->header.stamp.toSec();
    last_tick_wall_ = ros::WallTime::now();
    if (!started_) {
      started_ = true;
      wall_start_ = last_tick_wall_;
      sim_start_ = last_tick_;
    }
    if (!lockstep_ || !wait_for_frames_) {
      Answer();
    } else if (!tick->image_published) {
      queue_->addCallback(boost::make_shared<QueuedCall>([this, tick] {
        if (pending_ == tick) Answer();
      }), QueueId());
    } else if (FrameThrough()) {
      Answer();
    }
  }

  // The pending tick's image has come through the pipeline: a frame stamped within its period
  // (the image is stamped at most one period before the tick, after the previous tick).
  bool FrameThrough() const { return pending_ && pending_->image_published && newest_frame_ > period_start_; }

  void OnEkfStatus(const imav_msgs::FilterStatusConstPtr& status) {
    health_ = HealthFromStatus(*status);
    sigma_ = std::isfinite(status->position_sigma_max) ? status->position_sigma_max : INFINITY;
    if (status->last_frame_stamp.toSec() > newest_frame_) newest_frame_ = status->last_frame_stamp.toSec();
    if (lockstep_ && wait_for_frames_ && FrameThrough()) Answer();
  }

  void OnEkfOdom(const nav_msgs::OdometryConstPtr& odom) {
    std::string error;
    if (StateFromOdometry(*odom, &ekf_state_, &error)) {
      have_ekf_ = true;
    } else {
      NODELET_WARN_THROTTLE(1.0, "ignoring %s: %s", topics::kEkfOdom, error.c_str());
    }
  }

  void OnGroundTruth(const nav_msgs::OdometryConstPtr& odom) {
    std::string error;
    if (StateFromOdometry(*odom, &gt_state_, &error)) {
      have_gt_ = true;
    } else {
      NODELET_WARN_THROTTLE(1.0, "ignoring %s: %s", topics::kGroundTruth, error.c_str());
    }
  }

  void OnLandmarks(const imav_msgs::LandmarkDetectionsConstPtr& detections) {
    const double t = detections->header.stamp.toSec();
    bool door = false, window = false;
    SeenLandmarks(*detections, &door, &window);
    last_image_ = t;
    if (door) door_seen_ = t;
    if (window) window_seen_ = t;
    if (pose_source_ == "ground_truth") {
      if (t > newest_frame_) newest_frame_ = t;
      if (lockstep_ && wait_for_frames_ && FrameThrough()) Answer();
    }
  }

  void OnNavdata(const imav_msgs::NavdataConstPtr& navdata) { flight_ = FlightFromNavdata(*navdata); }

  void OnCollision(const imav_msgs::CollisionConstPtr& collision) {
    collisions_ = std::max<int>(collisions_, static_cast<int>(collision->count));
    crashed_ = crashed_ || collision->crashed;
    NODELET_WARN("collision %u with %s at %.2f m/s%s", collision->count, collision->with.c_str(),
                 collision->impact_speed, collision->crashed ? ": CRASHED" : "");
  }

  Observation Observe(double t) const {
    Observation o;
    o.t = t;
    if (pose_source_ == "ground_truth") {
      o.have_estimate = have_gt_;
      o.estimate = gt_state_;
      o.health = have_gt_ ? FilterHealth::kRunning : FilterHealth::kUninitialised;
      o.position_sigma = 0.0;
    } else {
      o.have_estimate = have_ekf_ && health_ == FilterHealth::kRunning;
      o.estimate = ekf_state_;
      o.health = health_;
      o.position_sigma = sigma_;
    }
    o.flight = flight_;
    o.door_seen = door_seen_;
    o.window_seen = window_seen_;
    o.last_image = last_image_;
    o.crashed = crashed_;
    return o;
  }

  // The command of the pending tick's period, then the ack.
  void Answer() {
    const imav_msgs::SimTickConstPtr tick = pending_;
    pending_.reset();
    const double t = tick->header.stamp.toSec();
    sim_now_ = t;
    const size_t decisions_before = machine_->decisions().size();
    const Output out = machine_->Step(Observe(t));
    for (size_t i = decisions_before; i < machine_->decisions().size(); ++i) {
      const Decision& d = machine_->decisions()[i];
      NODELET_INFO("[mission t=%.2f %s] %s", d.t - sim_start_, d.state.c_str(), d.text.c_str());
    }
    Digest(t, out);
    if (out.takeoff) takeoff_pub_.publish(boost::make_shared<std_msgs::Empty>());
    if (out.land) land_pub_.publish(boost::make_shared<std_msgs::Empty>());
    cmd_pub_.publish(boost::make_shared<geometry_msgs::Twist>(TwistFromCommand(out.cmd)));
    PublishState(tick->header.stamp);
    if (lockstep_) ack_pub_.publish(tick);
    if (machine_->done()) Finish("");
  }

  // FNV-1a over the bits of every answer (its stamp and what was sent): one number that tells
  // whether two flights commanded exactly the same (logged at the end).
  void Digest(double t, const Output& out) {
    const double values[] = {t, out.cmd.forward, out.cmd.left, out.cmd.up, out.cmd.yaw_rate,
                             out.takeoff ? 1.0 : 0.0, out.land ? 1.0 : 0.0};
    const auto* bytes = reinterpret_cast<const unsigned char*>(values);
    for (size_t i = 0; i < sizeof(values); ++i) command_digest_ = (command_digest_ ^ bytes[i]) * 0x100000001b3ULL;
    ++answers_;
  }

  void PublishState(const ros::Time& stamp) {
    auto msg = boost::make_shared<imav_msgs::MissionState>();
    msg->header.stamp = stamp;
    msg->header.frame_id = frames::kWorld;
    msg->state = StateName(machine_->state());
    msg->behaviour = machine_->behaviour();
    msg->entry = machine_->entry();
    if (!machine_->decisions().empty()) msg->last_decision = machine_->decisions().back().text;
    msg->target.x = machine_->target().x();
    msg->target.y = machine_->target().y();
    msg->target.z = machine_->target().z();
    state_pub_.publish(msg);
  }

  void OnWatchdog(const ros::WallTimerEvent&) {
    if (!machine_ || finished_ || !started_) return;
    const double silent = (ros::WallTime::now() - last_tick_wall_).toSec();
    if (silent > stall_timeout_s_) {
      NODELET_ERROR("no sim/tick for %.0f wall seconds: the simulator stalled; ending the mission", silent);
      Finish("simulator_stalled");
    }
  }

  void Finish(const std::string& override_reason) {
    finished_ = true;
    Result result = Evaluate(*machine_, arena_, FinalTruth{have_gt_, gt_state_.position, collisions_});
    if (!override_reason.empty()) {
      result.reason = override_reason;
      result.success = false;
    }
    result.sim_time_s = sim_now_ - sim_start_;
    result.wall_time_s = (ros::WallTime::now() - wall_start_).toSec();
    result.pose_source = pose_source_;
    const std::string json = ToJson(result);
    char summary[320];
    std::snprintf(summary, sizeof(summary),
                  "mission %s: %s, entry '%s', landed inside %s, %d collisions, %.1f s sim in %.1f s wall; "
                  "command digest %016llx over %llu answers",
                  result.success ? "SUCCEEDED" : "FAILED", result.reason.c_str(), result.entry.c_str(),
                  result.landed_inside ? "yes" : "no", result.collisions, result.sim_time_s, result.wall_time_s,
                  static_cast<unsigned long long>(command_digest_), static_cast<unsigned long long>(answers_));
    if (result.success) {
      NODELET_INFO("%s", summary);
    } else {
      NODELET_WARN("%s", summary);
    }
    if (!result_file_.empty()) {
      const std::string tmp = result_file_ + ".tmp";
      std::ofstream out(tmp);
      out << json << "\n";
      out.close();
      if (!out || std::rename(tmp.c_str(), result_file_.c_str()) != 0) {
        NODELET_ERROR("cannot write the result to '%s'", result_file_.c_str());
      }
    }
    PublishState(ros::Time(std::max(sim_now_, 0.0)));
    if (exit_when_done_) {
      NODELET_INFO("mission over: shutting the manager down so the launch ends");
      ros::requestShutdown();
    }
  }

  // Parameters.
  std::string result_file_, pose_source_;
  DroneLimits limits_;
  bool lockstep_ = true, exit_when_done_ = true;
  double stall_timeout_s_ = 30.0, pipeline_wait_s_ = 20.0;
  std::vector<std::string> pipeline_topics_;
  ros::WallTime init_wall_;
  ros::WallTimer pipeline_timer_;
  Arena arena_;
  std::unique_ptr<StateMachine> machine_;
  // What the mission knows.
  State ekf_state_, gt_state_;
  bool have_ekf_ = false, have_gt_ = false;
  FilterHealth health_ = FilterHealth::kUninitialised;
  double sigma_ = INFINITY;
  Flight flight_ = Flight::kUnknown;
  double door_seen_ = kNever, window_seen_ = kNever, last_image_ = kNever;
  int collisions_ = 0;
  bool crashed_ = false;
  // Lockstep.
  imav_msgs::SimTickConstPtr pending_;
  double newest_frame_ = kNever;           // the newest frame the pipeline has processed
  // The pending tick's period, (period_start_, last_tick_]; the first starts at the simulator's t = 0,
  // so a status with no frame yet (last_frame_stamp 0) never answers a tick.
  double last_tick_ = 0.0, period_start_ = 0.0;
  bool wait_for_frames_ = true;           // false when the pipeline was incomplete at the start
  bool started_ = false, finished_ = false;
  uint64_t command_digest_ = 0xcbf29ce484222325ULL, answers_ = 0;
  double sim_start_ = 0.0, sim_now_ = 0.0;
  ros::WallTime wall_start_, last_tick_wall_;

  ros::Publisher cmd_pub_, takeoff_pub_, land_pub_, state_pub_, ack_pub_;
  ros::Subscriber tick_sub_, gt_sub_, landmarks_sub_, navdata_sub_, collision_sub_, odom_sub_, status_sub_;
  ros::WallTimer watchdog_;
  ros::CallbackQueueInterface* queue_ = nullptr;
};

}  // namespace imav::mission

PLUGINLIB_EXPORT_CLASS(imav::mission::MissionNodelet, nodelet::Nodelet)
