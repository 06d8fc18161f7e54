// What clocks the mission: when it takes a step, and at which time. One small interface, two kinds:
//   LockstepTicks  the simulator's sim/tick, each answered on sim/ack once its period's data have
//                  gone through the pipeline (docs/architecture.md, Lockstep): deterministic;
//   TimerSteps     its inputs and a timer: a step as each frame comes through the pipeline, and
//                  steps of a timer at a fixed rate of ROS time (wall time on a real drone, the
//                  free-running simulator's clock otherwise) between them, on the newest inputs.
// The same mission code flies either. Every method is called, and every step runs, with the
// mission's mutex held (the sources' own callbacks take it).
#pragma once

#include <imav_msgs/SimTick.h>
#include <ros/callback_queue_interface.h>
#include <ros/ros.h>

#include <functional>
#include <mutex>
#include <string>
#include <vector>

namespace imav::mission {

class StepSource {
 public:
  using StepFn = std::function<void(const ros::Time& t)>;  // one control step at time t
  virtual ~StepSource() = default;
  virtual void Start() = 0;  // steps from now on
  virtual void Stop() = 0;   // no more steps
  // The mission is over: no more steps (lockstep keeps answering ticks so the simulator runs on).
  virtual void Finish() {}
  // The pipeline has processed the frame stamped `stamp` (the EKF's status, or the detector's
  // landmarks when the mission flies on ground truth).
  virtual void FrameThrough(double /*stamp*/) {}
  // Whether every frame will come through (false while a module on the pipeline is stopped or silent).
  virtual void SetFramesExpected(bool /*expected*/) {}
  virtual std::string Describe() const = 0;
};

class LockstepTicks : public StepSource {
 public:
  struct Options {
    std::vector<std::string> pipeline_topics;  // advertised by all before sim/tick is subscribed
    double pipeline_wait_s = 20.0;   // wall s; then it starts anyway, answering every tick at once
    double stall_timeout_s = 30.0;   // wall s without a tick: on_stall
  };
  LockstepTicks(const ros::NodeHandle& nh, std::mutex* mutex, StepFn step,
                std::function<void(const std::string&)> on_stall);
  ~LockstepTicks() override;
  void SetOptions(const Options& options) { options_ = options; }
  void Start() override;  // a fresh flight: everything of the last one forgotten
  void Stop() override;
  void Finish() override;
  void FrameThrough(double stamp) override;
  void SetFramesExpected(bool expected) override;
  std::string Describe() const override;

 private:
  void OnPipelineCheck();
  void OnTick(const imav_msgs::SimTickConstPtr& tick);
  void OnWatchdog();
  bool Through() const;  // the pending tick's image has been processed
  void AnswerAfterQueued(const imav_msgs::SimTickConstPtr& tick);
  void Answer();
  uint64_t QueueId() const { return reinterpret_cast<uint64_t>(this); }

  ros::NodeHandle nh_;
  std::mutex* mutex_;
  Options options_;
  StepFn step_;
  std::function<void(const std::string&)> on_stall_;
  ros::CallbackQueueInterface* queue_;
  ros::Publisher ack_pub_;
  ros::Subscriber tick_sub_;
  ros::WallTimer pipeline_timer_, watchdog_;
  ros::WallTime start_wall_, last_tick_wall_;
  uint64_t generation_ = 0;  // one per Start and Stop: a deferred answer checks it
  bool running_ = false, finished_ = false, stalled_ = false;
  bool pipeline_complete_ = true;  // false: the pipeline was incomplete at the start
  bool frames_expected_ = true;
  imav_msgs::SimTickConstPtr pending_;
  double newest_frame_ = -1.0;     // the newest frame the pipeline has processed
  // The pending tick's period, (period_start_, last_tick_]; the first starts at the simulator's
  // t = 0, so a status with no frame yet (last_frame_stamp 0) never answers a tick.
  double last_tick_ = 0.0, period_start_ = 0.0;
};

class TimerSteps : public StepSource {
 public:
  TimerSteps(const ros::NodeHandle& nh, std::mutex* mutex, double rate_hz, StepFn step);
  void Start() override;
  void Stop() override;
  void Finish() override { Stop(); }
  void FrameThrough(double stamp) override;
  std::string Describe() const override;

 private:
  ros::NodeHandle nh_;
  std::mutex* mutex_;
  double rate_hz_;
  StepFn step_;
  ros::Timer timer_;
  bool running_ = false;
  ros::Time last_;
};

}  // namespace imav::mission
