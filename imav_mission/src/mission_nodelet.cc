// imav_mission/Mission: flies the IMAV mission (state machine + position controller), one step per
// control period of its step source (imav_mission/ros/step_source.h):
//   lockstep (true): the simulator's sim/tick, answered on sim/ack once the period's data have gone
//                    through the pipeline (docs/architecture.md, Lockstep); deterministic;
//   lockstep false:  a timer of its own at ~control_rate Hz of ROS time, on the newest inputs; the
//                    way to fly a free-running simulator or a real drone.
// Time is the step's stamp; nothing reads ros::Time::now() for the algorithm.
//
// A module (imav_common/ros/module.h). It obeys the process monitor (modules/health): a module of
// ~critical_modules (detector, pnp, ekf) reported unhealthy is a failsafe, hover then land, with the
// reason module_unhealthy (not camera_lost: a stopped detector is no dark camera); and while a
// module on the pipeline is stopped or silent, lockstep stops waiting for frames. When the EKF
// reports itself LOST the mission requests its ~recover (~ekf_module), at most
// max_recoveries times (the mission file's safety). Stopped, the mission takes no step (a lockstep
// simulator then waits for its answers); ~reset rereads the run parameters below and flies anew.
//
// Parameters (private). Read once: pose_source (ekf | ground_truth), lockstep (true), control_rate
// (30 Hz, timer steps only), pipeline_wait_s (20, wall s to wait for the pipeline's nodelets),
// stall_timeout_s (30, wall s without a tick: the mission ends as "simulator_stalled"),
// critical_modules ([detector, pnp, ekf]), ekf_module (ekf: whose ~recover it calls). Reread on reset:
// arena_file, mission_file (required); result_file (""=none); entry ("" = the mission file's
// choice; window | door); max_tilt_deg (12), max_vz (0.7), max_yaw_rate_deg (100): the drone's
// limits; exit_when_done (true: ros::requestShutdown when the mission ends).
#include <imav_msgs/Collision.h>
#include <imav_msgs/StackHealth.h>
#include <sensor_msgs/CameraInfo.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <std_msgs/Empty.h>
#include <std_srvs/Trigger.h>

#include <boost/make_shared.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <vector>

#include "imav_common/names.h"
#include "imav_common/ros/module.h"
#include "imav_mission/mission_messages.h"
#include "imav_mission/result.h"
#include "imav_mission/ros/step_source.h"

namespace imav::mission {

class MissionNodelet : public Module {
  bool Setup(std::string* error) override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    pnh.param<std::string>("pose_source", pose_source_, "ekf");
    bool lockstep = true;
    pnh.param("lockstep", lockstep, true);
    double control_rate = 30.0, pipeline_wait_s = 20.0, stall_timeout_s = 30.0;
    pnh.param("control_rate", control_rate, control_rate);
    pnh.param("pipeline_wait_s", pipeline_wait_s, pipeline_wait_s);
    pnh.param("stall_timeout_s", stall_timeout_s, stall_timeout_s);
    critical_modules_ = {"detector", "pnp", "ekf"};
    pnh.param("critical_modules", critical_modules_, critical_modules_);
    std::string ekf_module = "ekf";
    pnh.param("ekf_module", ekf_module, ekf_module);
    ekf_module_ = nh.resolveName(ekf_module);
    if (pose_source_ != "ekf" && pose_source_ != "ground_truth") {
      return *error = "~pose_source must be ekf or ground_truth, got '" + pose_source_ + "'", false;
    }
    if (!(stall_timeout_s > 0.0)) return *error = "~stall_timeout_s must be > 0", false;
    if (!(pipeline_wait_s >= 0.0)) return *error = "~pipeline_wait_s must be >= 0", false;
    if (!(control_rate > 0.0 && control_rate <= 200.0)) return *error = "~control_rate must be in (0, 200] Hz", false;
    for (std::string& m : critical_modules_) m = nh.resolveName(m);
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
    recover_client_ = nh.serviceClient<std_srvs::Trigger>(ekf_module_ + "/recover");

    gt_sub_ = nh.subscribe(topics::kGroundTruth, 10, &MissionNodelet::OnGroundTruth, this);
    landmarks_sub_ = nh.subscribe(topics::kLandmarks, 10, &MissionNodelet::OnLandmarks, this);
    camera_info_sub_ = nh.subscribe(topics::kFrontCameraInfo, 10, &MissionNodelet::OnCameraInfo, this);
    navdata_sub_ = nh.subscribe(topics::kNavdata, 10, &MissionNodelet::OnNavdata, this);
    collision_sub_ = nh.subscribe(topics::kCollision, 10, &MissionNodelet::OnCollision, this);
    health_sub_ = nh.subscribe(topics::kModuleHealth, 10, &MissionNodelet::OnHealth, this);
    if (pose_source_ == "ekf") {
      odom_sub_ = nh.subscribe(topics::kEkfOdom, 10, &MissionNodelet::OnEkfOdom, this);
      status_sub_ = nh.subscribe(topics::kEkfStatus, 10, &MissionNodelet::OnEkfStatus, this);
    }
    const auto step = [this](const ros::Time& t) { Step(t); };
    if (lockstep) {
      auto ticks = std::make_unique<LockstepTicks>(nh, mutex(), step, [this](const std::string& why) {
        NODELET_ERROR("%s; ending the mission", why.c_str());
        Finish("simulator_stalled");
      });
      // sim/tick too: roscpp links a subscriber in this process to a publisher twice when the two
      // are made at the same moment on two threads (its subscribe and advertise both add the
      // intraprocess link), and every tick would come twice. Once the master lists the publisher,
      // its advertise is over.
      LockstepTicks::Options options;
      options.pipeline_topics = {topics::kLandmarks, topics::kSimTick};
      if (pose_source_ == "ekf") {
        options.pipeline_topics = {topics::kLandmarks, topics::kPnpFrame, topics::kEkfStatus, topics::kEkfOdom,
                                   topics::kSimTick};
      }
      options.pipeline_wait_s = pipeline_wait_s;
      options.stall_timeout_s = stall_timeout_s;
      ticks->SetOptions(options);
      source_ = std::move(ticks);
    } else {
      source_ = std::make_unique<TimerSteps>(nh, mutex(), control_rate, step);
    }
    return true;
  }

  bool Configure(std::string* error) override {
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    std::string arena_file, mission_file, entry;
    double max_tilt_deg = 12.0, max_yaw_rate_deg = 100.0;
    limits_ = DroneLimits{};
    pnh.param<std::string>("arena_file", arena_file, "");
    pnh.param<std::string>("mission_file", mission_file, "");
    pnh.param<std::string>("result_file", result_file_, "");
    pnh.param<std::string>("entry", entry, "");
    pnh.param("max_tilt_deg", max_tilt_deg, max_tilt_deg);
    pnh.param("max_vz", limits_.max_vz, limits_.max_vz);
    pnh.param("max_yaw_rate_deg", max_yaw_rate_deg, max_yaw_rate_deg);
    pnh.param("exit_when_done", exit_when_done_, true);
    limits_.max_tilt = max_tilt_deg * M_PI / 180.0;
    limits_.max_yaw_rate = max_yaw_rate_deg * M_PI / 180.0;
    std::string bad;
    if (arena_file.empty()) bad = "~arena_file is not set (imav_common/config/arena.yaml)";
    else if (mission_file.empty()) bad = "~mission_file is not set (imav_mission/config/mission.yaml)";
    else if (!entry.empty() && entry != "window" && entry != "door") bad = "~entry must be window, door or empty, got '" + entry + "'";
    else bad = ValidateLimits(limits_);
    if (!bad.empty()) return *error = bad, false;
    source_->Stop();
    try {
      arena_ = LoadArena(arena_file);
      MissionSpec spec = LoadMissionSpec(mission_file, arena_);
      if (!entry.empty()) spec.preferred_entry = entry;
      bad = ValidateGains(spec.gains);
      if (!bad.empty()) throw MissionSpecError(bad);
      machine_ = std::make_unique<StateMachine>(spec, arena_, limits_);
      NODELET_INFO("mission from %s: %zu behaviours, preferred entry %s, pose_source %s, steps on %s; limits: "
                   "tilt %.1f deg, vz %.2f m/s, yaw rate %.0f deg/s; result to '%s'",
                   mission_file.c_str(), spec.behaviours.size(), spec.preferred_entry.c_str(), pose_source_.c_str(),
                   source_->Describe().c_str(), max_tilt_deg, limits_.max_vz, max_yaw_rate_deg, result_file_.c_str());
    } catch (const std::exception& e) {
      return *error = e.what(), false;
    }
    // A new flight: nothing of the last one is kept.
    ekf_state_ = gt_state_ = State{};
    have_ekf_ = have_gt_ = false;
    health_ = FilterHealth::kUninitialised;
    sigma_ = INFINITY;
    flight_ = Flight::kUnknown;
    door_seen_ = window_seen_ = last_image_ = kNever;
    collisions_ = 0;
    crashed_ = false;
    unhealthy_.clear();
    started_ = finished_ = false;
    command_digest_ = 0xcbf29ce484222325ULL;
    answers_ = 0;
    sim_start_ = sim_now_ = 0.0;
    return true;  // the steps begin in OnStart
  }

  void OnStart() override { source_->Start(); }
  void OnStop() override { source_->Stop(); }

  // An input while the flight goes on (once the mission is over, nothing more is taken in). The
  // mission's main input is its step; what it observes are side inputs.
  bool Take(const ros::Time& stamp) { return !finished_ && Accepting(stamp); }

  void OnEkfStatus(const imav_msgs::FilterStatusConstPtr& status) {
    auto lock = Lock();
    if (!Take(status->header.stamp)) return;
    health_ = HealthFromStatus(*status);
    sigma_ = std::isfinite(status->position_sigma_max) ? status->position_sigma_max : INFINITY;
    source_->FrameThrough(status->last_frame_stamp.toSec());
  }

  void OnEkfOdom(const nav_msgs::OdometryConstPtr& odom) {
    auto lock = Lock();
    if (!Take(odom->header.stamp)) return;
    std::string error;
    if (StateFromOdometry(*odom, &ekf_state_, &error)) {
      have_ekf_ = true;
    } else {
      NODELET_WARN_THROTTLE(1.0, "ignoring %s: %s", topics::kEkfOdom, error.c_str());
      Rejected(odom->header.stamp, "bad_odometry", error);
    }
  }

  void OnGroundTruth(const nav_msgs::OdometryConstPtr& odom) {
    auto lock = Lock();
    if (!Take(odom->header.stamp)) return;
    std::string error;
    if (StateFromOdometry(*odom, &gt_state_, &error)) {
      have_gt_ = true;
    } else {
      NODELET_WARN_THROTTLE(1.0, "ignoring %s: %s", topics::kGroundTruth, error.c_str());
      Rejected(odom->header.stamp, "bad_ground_truth", error);
    }
  }

  void OnLandmarks(const imav_msgs::LandmarkDetectionsConstPtr& detections) {
    auto lock = Lock();
    if (!Take(detections->header.stamp)) return;
    const double t = detections->header.stamp.toSec();
    bool door = false, window = false;
    SeenLandmarks(*detections, &door, &window);
    if (door) door_seen_ = t;
    if (window) window_seen_ = t;
    if (pose_source_ == "ground_truth") source_->FrameThrough(t);
  }

  // The camera stream itself (every image comes with its camera_info), so that a stopped detector
  // is a module failure and never passes for a camera that went dark.
  void OnCameraInfo(const sensor_msgs::CameraInfoConstPtr& info) {
    auto lock = Lock();
    if (!Take(info->header.stamp)) return;
    last_image_ = info->header.stamp.toSec();
  }

  void OnNavdata(const imav_msgs::NavdataConstPtr& navdata) {
    auto lock = Lock();
    if (!Take(navdata->header.stamp)) return;
    flight_ = FlightFromNavdata(*navdata);
  }

  void OnCollision(const imav_msgs::CollisionConstPtr& collision) {
    auto lock = Lock();
    if (!Take(collision->header.stamp)) return;
    collisions_ = std::max<int>(collisions_, static_cast<int>(collision->count));
    crashed_ = crashed_ || collision->crashed;
    NODELET_WARN("collision %u with %s at %.2f m/s%s", collision->count, collision->with.c_str(),
                 collision->impact_speed, collision->crashed ? ": CRASHED" : "");
  }

  // The process monitor's verdict: which critical module is unhealthy, and whether every frame will
  // still come through the pipeline.
  void OnHealth(const imav_msgs::StackHealthConstPtr& health) {
    auto lock = Lock();
    if (!Take(health->header.stamp)) return;
    std::string unhealthy;
    bool frames_expected = true;
    for (const imav_msgs::ModuleHealth& m : health->modules) {
      if (std::find(critical_modules_.begin(), critical_modules_.end(), m.module) == critical_modules_.end()) continue;
      if (m.level != imav_msgs::ModuleHealth::ERROR) continue;  // ok, not heard from yet, recovering
      // A FAILED module still answers every frame. A FAILED EKF is the ekf_lost failsafe's, which
      // reads the EKF's own status in the pipeline's order and asks for its recovery: the monitor's
      // verdict runs on threads of its own and may come before that status or after the recovery
      // began, so acting on it would make a lockstep flight depend on thread timing.
      const bool failed = m.state == imav_msgs::ModuleAlive::FAILED;
      if (!(failed && m.module == ekf_module_)) {
        unhealthy += (unhealthy.empty() ? "" : "; ") + m.module + ": " + m.message;
      }
      if (!failed) frames_expected = false;  // stopped, silent, or its outputs stopped
    }
    if (unhealthy != unhealthy_) {
      if (!unhealthy.empty()) NODELET_WARN("unhealthy: %s", unhealthy.c_str());
      else if (!unhealthy_.empty()) NODELET_INFO("every critical module healthy again");
      unhealthy_ = unhealthy;
    }
    source_->SetFramesExpected(frames_expected);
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
    o.unhealthy = unhealthy_;
    return o;
  }

  // One control step at the source's time t (held: the module's lock).
  void Step(const ros::Time& stamp) {
    if (!machine_ || finished_ || !running()) return;
    const double t = stamp.toSec();
    if (!TakeInput(stamp)) return;
    if (!started_) {
      started_ = true;
      wall_start_ = ros::WallTime::now();
      sim_start_ = t;
    }
    sim_now_ = t;
    const size_t decisions_before = machine_->decisions().size();
    const Output out = machine_->Step(Observe(t));
    for (size_t i = decisions_before; i < machine_->decisions().size(); ++i) {
      const Decision& d = machine_->decisions()[i];
      NODELET_INFO("[mission t=%.2f %s] %s", d.t - sim_start_, d.state.c_str(), d.text.c_str());
    }
    Digest(t, out);
    if (out.recover_ekf) RequestEkfRecovery(stamp);
    if (out.takeoff) takeoff_pub_.publish(boost::make_shared<std_msgs::Empty>());
    if (out.land) land_pub_.publish(boost::make_shared<std_msgs::Empty>());
    cmd_pub_.publish(boost::make_shared<geometry_msgs::Twist>(TwistFromCommand(out.cmd)));
    PublishState(stamp);
    Produced(stamp);
    if (machine_->done()) Finish("");
  }

  // The EKF's ~recover, from this step: it is served on the EKF's own thread under its lock, so in
  // lockstep it happens at the same point of the flight on every run.
  void RequestEkfRecovery(const ros::Time& stamp) {
    std_srvs::Trigger srv;
    if (recover_client_.call(srv) && srv.response.success) {
      NODELET_INFO("%s: %s", recover_client_.getService().c_str(), srv.response.message.c_str());
    } else {
      const std::string why = recover_client_.getService() + " refused or unreachable: " + srv.response.message;
      NODELET_WARN("%s", why.c_str());
      ReportError(stamp, "recover_failed", why);
    }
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

  void Finish(const std::string& override_reason) {
    finished_ = true;
    source_->Finish();
    Result result = Evaluate(*machine_, arena_, FinalTruth{have_gt_, gt_state_.position, collisions_});
    if (!override_reason.empty()) {
      result.reason = override_reason;
      result.success = false;
    }
    result.sim_time_s = sim_now_ - sim_start_;
    result.wall_time_s = started_ ? (ros::WallTime::now() - wall_start_).toSec() : 0.0;
    result.pose_source = pose_source_;
    result.command_digest = command_digest_;
    result.answers = answers_;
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
  std::vector<std::string> critical_modules_;
  std::string ekf_module_;
  DroneLimits limits_;
  bool exit_when_done_ = true;
  Arena arena_;
  std::unique_ptr<StateMachine> machine_;
  std::unique_ptr<StepSource> source_;
  // What the mission knows.
  State ekf_state_, gt_state_;
  bool have_ekf_ = false, have_gt_ = false;
  FilterHealth health_ = FilterHealth::kUninitialised;
  double sigma_ = INFINITY;
  Flight flight_ = Flight::kUnknown;
  double door_seen_ = kNever, window_seen_ = kNever, last_image_ = kNever;
  int collisions_ = 0;
  bool crashed_ = false;
  std::string unhealthy_;  // the critical modules the monitor reports unhealthy, and why
  // The flight.
  bool started_ = false, finished_ = false;
  uint64_t command_digest_ = 0xcbf29ce484222325ULL, answers_ = 0;
  double sim_start_ = 0.0, sim_now_ = 0.0;
  ros::WallTime wall_start_;

  ros::Publisher cmd_pub_, takeoff_pub_, land_pub_, state_pub_;
  ros::Subscriber gt_sub_, landmarks_sub_, camera_info_sub_, navdata_sub_, collision_sub_, odom_sub_, status_sub_, health_sub_;
  ros::ServiceClient recover_client_;
};

}  // namespace imav::mission

PLUGINLIB_EXPORT_CLASS(imav::mission::MissionNodelet, nodelet::Nodelet)
