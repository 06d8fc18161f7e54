// imav_sim/Simulator: the simulated AR.Drone 2.0 with the real driver's topics, owning /clock.
//
// The simulation runs in its own thread, one camera period at a time: it applies the commands that
// arrived, steps the physics through the period, publishes the period's data (clock and IMU,
// navdata, sonar, ground truth and tf, collisions, then image, camera_info and ground-truth
// corners), then sim/tick. In lockstep it waits until sim/ack returns that tick's stamp (or a
// wall-clock timeout); free running it paces itself by real_time_factor (0 = as fast as possible).
// With command_latency_frames 1 (lockstep only) the answer to a tick acts one period later, so the
// next period is stepped and rendered while the stack answers; its data is still published only
// after the ack, so every consumer sees the same messages in the same order as without latency.
// A publisher thread makes each period's image (lens distortion and noise) and publishes the
// period while the simulation thread steps and draws the next one; periods are handed over one at
// a time, in order.
// Commands and acks are received on a callback queue of their own, served by one thread, so they
// are handled in the order they were published and never wait for the nodelet manager's workers.
// An ack stamped after the newest tick is refused with a warning (it would satisfy every later wait).
// A module (imav_common/ros/module.h), whose alive signal comes from the simulation thread, once
// per alive period of sim time. ~stop pauses the simulation at the end of the period in hand, once
// everything handed to the publisher is out (then nothing moves; commands are dropped); ~start goes
// on; ~reset ends the simulation and starts a new one at t = 0 with the parameters as they are now
// (seed, start pose, lighting, ...), which waits for its tick listeners as at launch. The
// simulation's threads never take the module's lock.
// ~driver_format (false; read once, at load): the real driver's interface instead of ours, for
// software-in-the-loop tests of launch/drone.launch: navdata as ardrone_autonomy/Navdata, no sonar
// topic, images also on ardrone/image_raw and ardrone/camera_info, stamps on the wall clock (the
// simulation's time plus the wall time of its start, as the driver stamps on arrival), and no
// /clock and no sim/tick. It needs lockstep false. Ground truth is still published, for the test.
#include <geometry_msgs/Twist.h>
#include <imav_msgs/SimTick.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/TimeReference.h>
#include <std_msgs/Empty.h>
#include <tf2_ros/transform_broadcaster.h>

#include <boost/make_shared.hpp>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <optional>
#include <thread>

#include "imav_common/names.h"
#include "imav_common/ros/module.h"
#include "imav_sim/distractors.h"
#include "imav_sim/sensor_link.h"
#include "ros_conversions.h"
#include "simulator_params.h"

namespace imav::sim {

class SimulatorNodelet : public Module {
 public:
  ~SimulatorNodelet() override {
    StopServices();
    StopSimulation();
    if (spinner_) spinner_->stop();
  }

 private:
  enum class RequestKind { kCommand, kTakeoff, kLand, kReset };
  struct Request {
    RequestKind kind;
    VelocityCommand command;
  };

  bool Setup(std::string*) override {
    ros::NodeHandle& nh = getNodeHandle();
    UseOwnHeartbeat();
    getPrivateNodeHandle().param("driver_format", driver_format_, false);
    imu_pub_ = nh.advertise<sensor_msgs::Imu>(topics::kImu, 100);
    if (driver_format_) {
      NODELET_INFO("driver_format: the ardrone_autonomy driver's topics, types and wall-clock stamps");
      navdata_pub_ = nh.advertise<ardrone_autonomy::Navdata>(topics::kNavdata, 50);
      driver_image_pub_ = nh.advertise<sensor_msgs::Image>(kDriverImage, 5);
      driver_info_pub_ = nh.advertise<sensor_msgs::CameraInfo>(kDriverCameraInfo, 5);
    } else {
      clock_pub_ = nh.advertise<rosgraph_msgs::Clock>("/clock", 10);
      navdata_pub_ = nh.advertise<imav_msgs::Navdata>(topics::kNavdata, 50);
      sonar_pub_ = nh.advertise<sensor_msgs::Range>(topics::kSonar, 50);
    }
    image_pub_ = nh.advertise<sensor_msgs::Image>(topics::kFrontImage, 5);
    info_pub_ = nh.advertise<sensor_msgs::CameraInfo>(topics::kFrontCameraInfo, 5);
    gt_pub_ = nh.advertise<nav_msgs::Odometry>(topics::kGroundTruth, 50);
    corners_pub_ = nh.advertise<imav_msgs::LandmarkDetections>(topics::kGroundTruthCorners, 5);
    image_time_pub_ = nh.advertise<sensor_msgs::TimeReference>(topics::kGroundTruthImageTime, 5);
    collision_pub_ = nh.advertise<imav_msgs::Collision>(topics::kCollision, 20);
    tick_pub_ = nh.advertise<imav_msgs::SimTick>(topics::kSimTick, 5);
    tf_ = std::make_unique<tf2_ros::TransformBroadcaster>();

    ros::NodeHandle input(nh);
    input.setCallbackQueue(&input_queue_);
    const auto hints = ros::TransportHints().tcpNoDelay();
    cmd_sub_ = input.subscribe(topics::kCmdVel, 20, &SimulatorNodelet::OnCmdVel, this, hints);
    takeoff_sub_ = input.subscribe<std_msgs::Empty>(topics::kTakeoff, 5,
                                                    [this](const std_msgs::EmptyConstPtr&) { Push({RequestKind::kTakeoff, {}}); }, nullptr, hints);
    land_sub_ = input.subscribe<std_msgs::Empty>(topics::kLand, 5,
                                                 [this](const std_msgs::EmptyConstPtr&) { Push({RequestKind::kLand, {}}); }, nullptr, hints);
    reset_sub_ = input.subscribe<std_msgs::Empty>(topics::kReset, 5,
                                                  [this](const std_msgs::EmptyConstPtr&) { Push({RequestKind::kReset, {}}); }, nullptr, hints);
    ack_sub_ = input.subscribe(topics::kSimAck, 5, &SimulatorNodelet::OnAck, this, hints);
    spinner_ = std::make_unique<ros::AsyncSpinner>(1, &input_queue_);
    spinner_->start();
    return true;
  }

  // A new simulation at t = 0 with the parameters as they are now (at load, and on ~reset); it
  // begins in OnStart.
  bool Configure(std::string* error) override {
    StopSimulation();
    std::string log;
    NodeletSettings settings;
    if (!ReadSettings(getPrivateNodeHandle(), &settings, &log, error)) {
      *error = "bad parameters: " + *error;
      return false;
    }
    NODELET_INFO("simulator parameters:\n%s", log.c_str());
    try {
      arena_ = LoadArena(settings.arena_file);
      camera_ = LoadCameraInfoYaml(settings.camera_info_file);
      mount_ = LoadCameraMount(settings.camera_mount_file);
    } catch (const std::exception& e) {
      *error = e.what();
      return false;
    }
    if (settings.distractors) settings.config.render.distractors = DefaultDistractors(arena_);
    bool sim_time = false;
    ros::param::get("/use_sim_time", sim_time);
    if (driver_format_ && settings.lockstep) {
      *error = "driver_format needs lockstep false: the real driver has no sim/tick";
      return false;
    }
    if (driver_format_ && sim_time) {
      NODELET_WARN("driver_format publishes no /clock, yet /use_sim_time is true: the stack's clock will not run");
    } else if (!driver_format_ && !sim_time) {
      NODELET_WARN("/use_sim_time is not true: the other nodes will not follow this simulator's /clock");
    }
    settings_ = settings;
    camera_info_ = ToCameraInfo(camera_);
    {
      std::lock_guard<std::mutex> lock(request_mutex_);
      requests_.clear();
    }
    {
      std::lock_guard<std::mutex> lock(ack_mutex_);
      acked_ = newest_tick_ = ros::Time();
    }
    {
      std::lock_guard<std::mutex> lock(publish_mutex_);
      handed_.reset();
      publishing_ = simulation_over_ = parked_ = false;
    }
    paused_ = false;
    sim_now_ = 0.0;
    return true;
  }

  // Pauses at the end of the period in hand, once the publisher has published everything.
  void OnStop() override {
    {
      std::lock_guard<std::mutex> lock(ack_mutex_);
      paused_ = true;
    }
    ack_cv_.notify_all();
    std::unique_lock<std::mutex> lock(publish_mutex_);
    if (!publish_cv_.wait_for(lock, std::chrono::seconds(10), [&] {
          return stop_ || !thread_.joinable() || (parked_ && !handed_ && !publishing_);
        })) {
      NODELET_WARN("~stop: the simulation did not come to rest within 10 s");
    }
  }

  // The simulation begins (after load and reset) or goes on (after ~stop).
  void OnStart() override {
    if (!thread_.joinable()) {
      stop_ = false;
      thread_ = std::thread(&SimulatorNodelet::Run, this);
      return;
    }
    {
      std::lock_guard<std::mutex> lock(ack_mutex_);
      paused_ = false;
    }
    ack_cv_.notify_all();
  }

  // Ends the simulation's threads (a period in the publisher's hands is dropped).
  void StopSimulation() {
    stop_ = true;
    // Under each mutex, so that no wait between its check of stop_ and its sleep misses this.
    for (std::mutex* m : {&ack_mutex_, &publish_mutex_}) {
      std::lock_guard<std::mutex> lock(*m);
    }
    ack_cv_.notify_all();
    publish_cv_.notify_all();
    if (thread_.joinable()) thread_.join();
  }

  // Throttled by wall time, per message text: ROS's throttle runs on sim time and swallows
  // everything in the first simulated second.
  bool Throttle(const std::string& key, double period_s) {
    std::lock_guard<std::mutex> lock(throttle_mutex_);
    const auto now = std::chrono::steady_clock::now();
    auto it = last_logged_.find(key);
    if (it != last_logged_.end() && now - it->second < std::chrono::duration<double>(period_s)) return false;
    last_logged_[key] = now;
    return true;
  }

  ros::Time SimNow() const { return ros::Time(sim_now_.load()); }
  // A stamp as published: the simulation's time, or with driver_format the wall clock's.
  double Stamp(double sim_t) const { return driver_format_ ? sim_t + stamp_offset_.load() : sim_t; }

  void OnCmdVel(const geometry_msgs::TwistConstPtr& msg) {
    if (!TakeInput(SimNow())) return;
    VelocityCommand c;
    std::string warning;
    const bool ok = SanitiseCommand(FromTwist(*msg), &c, &warning);
    if (!warning.empty() && Throttle(warning.substr(0, 20), 1.0)) NODELET_WARN("%s", warning.c_str());
    if (!ok) Rejected(SimNow(), "bad_command", warning);
    if (ok) Push({RequestKind::kCommand, c});
  }

  void OnAck(const imav_msgs::SimTickConstPtr& msg) {
    {
      std::lock_guard<std::mutex> lock(ack_mutex_);
      if (msg->header.stamp > newest_tick_) {
        if (Throttle("future ack", 1.0)) {
          NODELET_WARN("lockstep: refusing an ack stamped %.3f, after the newest tick (%.3f)",
                       msg->header.stamp.toSec(), newest_tick_.toSec());
        }
        Rejected(SimNow(), "future_ack", "an ack stamped after the newest tick");
        return;
      }
      if (msg->header.stamp > acked_) acked_ = msg->header.stamp;
    }
    ack_cv_.notify_all();
  }

  void Push(const Request& r) {
    if (r.kind != RequestKind::kCommand && !TakeInput(SimNow())) return;
    std::lock_guard<std::mutex> lock(request_mutex_);
    requests_.push_back(r);
  }

  // Commands that arrived since the last call, in arrival order.
  std::vector<Request> TakeRequests() {
    std::vector<Request> todo;
    std::lock_guard<std::mutex> lock(request_mutex_);
    todo.swap(requests_);
    return todo;
  }

  void ApplyRequests(const std::vector<Request>& todo, Simulator* sim) {
    for (const Request& r : todo) {
      FirmwareRequest f;
      f.command = r.command;
      f.kind = r.kind == RequestKind::kCommand   ? FirmwareRequest::Kind::kCommand
               : r.kind == RequestKind::kTakeoff ? FirmwareRequest::Kind::kTakeoff
               : r.kind == RequestKind::kLand    ? FirmwareRequest::Kind::kLand
                                                 : FirmwareRequest::Kind::kReset;
      const std::optional<RequestResult> res = sim->Submit(f);  // none yet: it acts later (a notice)
      if (!res || r.kind == RequestKind::kCommand) continue;
      if (res->accepted) {
        NODELET_INFO("t=%.3f: %s", sim->Now(), res->message.c_str());
      } else if (Throttle(res->message, 1.0)) {
        NODELET_WARN("t=%.3f: %s", sim->Now(), res->message.c_str());
      }
    }
  }

  void PublishClock(double t) {
    if (driver_format_) return;  // the driver's stack runs on the wall clock
    auto clock = boost::make_shared<rosgraph_msgs::Clock>();
    clock->clock = ros::Time(t);
    clock_pub_.publish(clock);
  }

  // One period as the stack receives it: the sensor streams as the link delivers them, the ground
  // truth and collisions as they happened, then sim/tick.
  void Publish(PeriodOutput* out, Delivery* delivery, const Simulator& sim) {
    for (const Arrived<ImuSample>& a : delivery->imu) {
      PublishClock(a.arrival);
      ImuSample s = a.sample;
      s.stamp = Stamp(a.stamp);
      imu_pub_.publish(ToImuMsg(s, settings_.config.navdata.attitude_noise_sigma));
    }
    for (const Arrived<NavdataSample>& a : delivery->navdata) {
      NavdataSample s = a.sample;
      s.stamp = Stamp(a.stamp);
      if (driver_format_) {
        navdata_pub_.publish(ToDriverNavdataMsg(s));
      } else {
        navdata_pub_.publish(ToNavdataMsg(s));
      }
    }
    for (const Arrived<SonarSample>& a : delivery->sonar) {
      if (driver_format_) break;  // the driver has no sonar topic: altd in navdata is all
      SonarSample s = a.sample;
      s.stamp = a.stamp;
      sonar_pub_.publish(ToRangeMsg(s, settings_.config.sonar));
    }
    for (GroundTruthSample s : out->ground_truth) {
      s.stamp = Stamp(s.stamp);
      gt_pub_.publish(ToOdometryMsg(s));
      tf_->sendTransform(ToTransformStamped(s));
    }
    for (CollisionEvent e : out->collisions) {
      e.stamp = Stamp(e.stamp);
      NODELET_WARN("t=%.3f: collision %u with %s (%s) at %.2f m/s%s", e.stamp, e.count, e.with.c_str(),
                   e.solid.c_str(), e.impact_speed, e.crashed ? ": CRASHED" : "");
      collision_pub_.publish(ToCollisionMsg(e));
    }
    for (const std::string& n : out->notices) NODELET_INFO("t=%.3f: %s", out->end, n.c_str());
    for (const std::string& n : delivery->notices) NODELET_WARN("t=%.3f: %s", out->end, n.c_str());
    if (delivery->imu.empty() || delivery->imu.back().arrival != out->end) PublishClock(out->end);
    auto tick = boost::make_shared<imav_msgs::SimTick>();
    tick->header.stamp = ros::Time(out->end);
    for (DeliveredFrame& d : delivery->frames) {
      CameraFrame& f = d.frame;
      auto exposure = boost::make_shared<sensor_msgs::TimeReference>();
      exposure->header.stamp = ros::Time(Stamp(d.stamp));
      exposure->time_ref = ros::Time(Stamp(f.stamp));
      exposure->source = "exposure";
      image_time_pub_.publish(exposure);
      f.stamp = Stamp(d.stamp);  // as the driver stamps it: the image, its camera_info and its truth alike
      if (f.rendered) {
        const sensor_msgs::ImagePtr image = ToImageMsg(&f, sim.Camera(), d.corruption);
        auto info = boost::make_shared<sensor_msgs::CameraInfo>(camera_info_);
        info->header.stamp = ros::Time(f.stamp);
        image_pub_.publish(image);
        info_pub_.publish(info);
        if (driver_format_) {  // the driver's active-camera topics carry the same frame
          driver_image_pub_.publish(image);
          driver_info_pub_.publish(info);
        }
        tick->image_published = true;
        tick->image_stamp = ros::Time(f.stamp);
      } else if (sim.HasRenderer() && Throttle("render", 5.0)) {
        NODELET_ERROR("frame %lu not rendered: %s", static_cast<unsigned long>(f.index), f.render_error.c_str());
      }
      corners_pub_.publish(ToCornersMsg(f, sim.Camera()));
    }
    {
      std::lock_guard<std::mutex> lock(ack_mutex_);
      newest_tick_ = tick->header.stamp;
    }
    if (!driver_format_) tick_pub_.publish(tick);
    Produced(tick->header.stamp);
  }

  // Lockstep: blocks until sim/ack has returned `stamp`, the wall-clock timeout, or shutdown.
  void WaitForAck(const ros::Time& stamp) {
    std::unique_lock<std::mutex> lock(ack_mutex_);
    const auto timeout = std::chrono::duration<double>(settings_.lockstep_timeout_s);
    if (!ack_cv_.wait_for(lock, timeout, [&] { return stop_ || paused_ || acked_ >= stamp; }) && Throttle("ack", 5.0)) {
      NODELET_WARN("lockstep: no sim/ack for t=%.3f within %.1f s (wall); going on", stamp.toSec(),
                            settings_.lockstep_timeout_s);
    }
  }

  // Lockstep: waits (wall clock, bounded) until the expected listeners (tick_subscribers: the
  // mission, which subscribes once the pipeline is ready) subscribe to the ticks, so no period is
  // lost. Not a recorder using sim time: it subscribes only once /clock is past zero.
  void WaitForTickSubscribers() {
    const auto wanted = static_cast<uint32_t>(settings_.tick_subscribers);
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(settings_.startup_timeout_s);
    while (!stop_ && ros::ok() && tick_pub_.getNumSubscribers() < wanted && std::chrono::steady_clock::now() < until) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    if (tick_pub_.getNumSubscribers() < wanted) {
      NODELET_WARN("lockstep: %u of %u expected listeners on sim/tick after %.0f s; starting anyway",
                   tick_pub_.getNumSubscribers(), wanted, settings_.startup_timeout_s);
    }
  }

  void Run() {
    std::unique_ptr<Renderer> renderer;
    // The images are made through the true lens (the simulator projects its ground-truth corners
    // through the same one); camera_info stays the nominal calibration.
    const TrueLens lens = DrawTrueLens(camera_, mount_, settings_.config.lens, settings_.config.seed);
    if (settings_.config.lens.kind != LensParams::Kind::kNominal) LogTrueLens(lens);
    if (settings_.render) {
      std::string error;
      RendererOptions options;
      options.margin = RenderMargin(settings_.config.render, std::max(lens.camera.K(0, 0), lens.camera.K(1, 1)));
      renderer = MakeOsMesaRenderer(arena_, lens.camera, options, &error);  // in this thread: the GL context lives here
      if (!renderer) NODELET_ERROR("no camera images: the renderer failed: %s", error.c_str());
    }
    // The images are made on the publisher thread, while the next period is stepped and drawn.
    SimulatorConfig config = settings_.config;
    config.develop_later = true;
    Simulator sim(arena_, camera_, mount_, config, std::move(renderer));
    SensorLink link(settings_.link, settings_.faults, settings_.config.seed, camera_.width, camera_.height);
    if (!link.Transparent()) {
      NODELET_INFO("sensor profile %s: the link delays, stamps%s and loses data as its parameters say",
                   settings_.sensor_profile.c_str(), settings_.link.stamp_on_arrival ? " on arrival" : "");
    }
    std::thread publisher(&SimulatorNodelet::PublishLoop, this, &sim, &link);
    NODELET_INFO("simulating at %.0f Hz physics, %s", settings_.config.physics_rate,
                 !settings_.lockstep                         ? "free running"
                 : settings_.command_latency_frames == 1 ? "lockstep, commands act one frame after their tick"
                                                         : "lockstep");
    if (!settings_.lockstep && settings_.command_latency_frames != 0) {
      NODELET_WARN("command_latency_frames applies in lockstep only: free running, commands act when they arrive");
    }
    try {
      Simulate(&sim);
    } catch (const std::exception& e) {
      NODELET_FATAL("the simulation stopped: %s", e.what());
    }
    {
      std::lock_guard<std::mutex> lock(publish_mutex_);
      simulation_over_ = true;
    }
    publish_cv_.notify_all();
    publisher.join();
  }

  void LogTrueLens(const TrueLens& lens) {
    const CameraModel& c = lens.camera;
    const Eigen::Vector3d rpy =
        RollPitchYaw(mount_.base_to_camera_link.linear().transpose() * lens.mount.base_to_camera_link.linear()) * 180.0 / M_PI;
    NODELET_INFO("lens %s: the images are made through fx %.2f fy %.2f cx %.2f cy %.2f k1 %.4f k2 %.4f p1 %.4f p2 %.4f, "
                 "the camera link turned by roll %.3f pitch %.3f yaw %.3f deg; camera_info and the mount stay nominal",
                 LensKindName(settings_.config.lens.kind), c.K(0, 0), c.K(1, 1), c.K(0, 2), c.K(1, 2), c.D[0], c.D[1],
                 c.D[2], c.D[3], rpy.x(), rpy.y(), rpy.z());
  }

  // The simulation thread's loop, one camera period at a time, until shutdown.
  void Simulate(Simulator* simulator) {
    Simulator& sim = *simulator;
    PublishClock(0.0);
    if (settings_.lockstep) WaitForTickSubscribers();
    const bool delayed = settings_.lockstep && settings_.command_latency_frames == 1;
    std::vector<Request> answered;  // delayed: the answers to the last published tick
    std::optional<double> published;  // delayed: the end of the last published period
    PeriodOutput out;
    bool cut_logged = false;
    auto wall_start = std::chrono::steady_clock::now();
    stamp_offset_ = driver_format_ ? ros::WallTime::now().toSec() : 0.0;  // sim t = 0 is now
    while (!stop_ && ros::ok()) {
      if (paused_) wall_start += Park();
      if (stop_) break;
      ApplyRequests(delayed ? answered : TakeRequests(), &sim);
      sim.RunPeriod(&out);
      sim_now_ = out.end;
      Heartbeat(ros::Time(out.end));
      if (delayed) {
        // Acks and commands share one ordered queue: once the ack is in, so is the whole answer
        // (from publishers in this process, as in mission.launch: TCP links keep no order).
        if (published) WaitForAck(ros::Time(*published));
        answered = TakeRequests();
        published = out.end;
      }
      const double end = out.end;
      if (!out.has_frame && !cut_logged) {
        NODELET_WARN("t=%.3f: camera cut (camera_cut_time %.3f s): no more images", end,
                     settings_.config.camera_cut_time);
        cut_logged = true;
      }
      HandOver(&out);
      if (settings_.lockstep) {
        if (!delayed) WaitForAck(ros::Time(end));  // delayed: waited before the next hand-over
      } else if (settings_.real_time_factor > 0) {
        // Pace: sim time end / rtf after the start, in wall time; shutdown interrupts the wait.
        const auto due = wall_start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                          std::chrono::duration<double>(end / settings_.real_time_factor));
        std::unique_lock<std::mutex> lock(ack_mutex_);
        ack_cv_.wait_until(lock, due, [&] { return stop_.load() || paused_; });
      }
    }
  }

  // ~stop: at rest until ~start (or shutdown); returns how long.
  std::chrono::steady_clock::duration Park() {
    const auto start = std::chrono::steady_clock::now();
    {
      std::lock_guard<std::mutex> lock(publish_mutex_);
      parked_ = true;
    }
    publish_cv_.notify_all();
    {
      std::unique_lock<std::mutex> lock(ack_mutex_);
      ack_cv_.wait(lock, [&] { return stop_ || !paused_; });
    }
    {
      std::lock_guard<std::mutex> lock(publish_mutex_);
      parked_ = false;
    }
    return std::chrono::steady_clock::now() - start;
  }

  // Gives the publisher `out` once it has published the period before (so at most one period is
  // in its hands, and a frame's renderer buffer is free again two periods on).
  void HandOver(PeriodOutput* out) {
    std::unique_lock<std::mutex> lock(publish_mutex_);
    publish_cv_.wait(lock, [&] { return stop_ || (!handed_ && !publishing_); });
    if (stop_) return;
    handed_ = std::move(*out);
    publish_cv_.notify_all();
  }

  // The publisher thread: makes each handed-over period's image and publishes the period, in order.
  void PublishLoop(Simulator* sim, SensorLink* link) {
    Delivery delivery;
    std::unique_lock<std::mutex> lock(publish_mutex_);
    for (;;) {
      publish_cv_.wait(lock, [&] { return handed_ || simulation_over_; });
      if (!handed_ || stop_) return;  // ended (a reset, or unloading): what is left is dropped
      PeriodOutput out = std::move(*handed_);
      handed_.reset();
      publishing_ = true;
      lock.unlock();
      try {
        sim->Develop(&out.frame);
        link->Push(&out);
        link->Deliver(out.end, &delivery);
        Publish(&out, &delivery, *sim);
      } catch (const std::exception& e) {  // the period is lost, the simulation goes on
        NODELET_ERROR("t=%.3f: the period could not be published: %s", out.end, e.what());
      }
      lock.lock();
      publishing_ = false;
      publish_cv_.notify_all();
    }
  }

  NodeletSettings settings_;
  Arena arena_;
  CameraModel camera_;
  CameraMount mount_;
  sensor_msgs::CameraInfo camera_info_;

  static constexpr const char* kDriverImage = "ardrone/image_raw";          // the driver's active camera
  static constexpr const char* kDriverCameraInfo = "ardrone/camera_info";
  bool driver_format_ = false;
  std::atomic<double> stamp_offset_{0.0};  // driver_format: wall s at sim t = 0
  ros::Publisher clock_pub_, imu_pub_, navdata_pub_, sonar_pub_, image_pub_, info_pub_, gt_pub_, corners_pub_,
      image_time_pub_, collision_pub_, tick_pub_, driver_image_pub_, driver_info_pub_;
  std::unique_ptr<tf2_ros::TransformBroadcaster> tf_;
  ros::Subscriber cmd_sub_, takeoff_sub_, land_sub_, reset_sub_, ack_sub_;
  ros::CallbackQueue input_queue_;
  std::unique_ptr<ros::AsyncSpinner> spinner_;

  std::mutex request_mutex_;
  std::vector<Request> requests_;
  std::mutex ack_mutex_;
  std::condition_variable ack_cv_;
  std::mutex publish_mutex_;  // the hand-over to the publisher thread
  std::condition_variable publish_cv_;
  std::optional<PeriodOutput> handed_;
  bool publishing_ = false, simulation_over_ = false;
  bool paused_ = false;   // ~stop asked for a rest (under ack_mutex_)
  bool parked_ = false;   // the simulation thread is at rest (under publish_mutex_)
  ros::Time acked_, newest_tick_;  // under ack_mutex_
  std::atomic<double> sim_now_{0.0};
  std::mutex throttle_mutex_;
  std::map<std::string, std::chrono::steady_clock::time_point> last_logged_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace imav::sim

PLUGINLIB_EXPORT_CLASS(imav::sim::SimulatorNodelet, nodelet::Nodelet)
