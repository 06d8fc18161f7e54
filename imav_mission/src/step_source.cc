#include "imav_mission/ros/step_source.h"

#include <ros/master.h>

#include <boost/make_shared.hpp>

#include "imav_common/names.h"
#include "imav_common/ros/queued_call.h"

namespace imav::mission {

LockstepTicks::LockstepTicks(const ros::NodeHandle& nh, std::mutex* mutex, StepFn step,
                             std::function<void(const std::string&)> on_stall)
    : nh_(nh), mutex_(mutex), step_(std::move(step)), on_stall_(std::move(on_stall)) {
  queue_ = nh_.getCallbackQueue();
  ack_pub_ = nh_.advertise<imav_msgs::SimTick>(topics::kSimAck, 10);
  // The timers run as long as the source lives and look at running_: stopping a timer or a
  // subscription waits for its callback, which may be waiting for the mission's mutex that Stop's
  // caller holds.
  pipeline_timer_ = nh_.createWallTimer(ros::WallDuration(0.05), [this](const ros::WallTimerEvent&) {
    std::lock_guard<std::mutex> lock(*mutex_);
    OnPipelineCheck();
  });
  watchdog_ = nh_.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) {
    std::lock_guard<std::mutex> lock(*mutex_);
    OnWatchdog();
  });
}

// A deferred answer must not run once the source is gone (removeByID waits for one being called).
LockstepTicks::~LockstepTicks() { queue_->removeByID(QueueId()); }

std::string LockstepTicks::Describe() const { return "lockstep on " + std::string(topics::kSimTick); }

void LockstepTicks::Start() {
  ++generation_;
  running_ = true;
  finished_ = stalled_ = false;
  pipeline_complete_ = frames_expected_ = true;
  pending_.reset();
  newest_frame_ = -1.0;
  last_tick_ = period_start_ = 0.0;
  start_wall_ = last_tick_wall_ = ros::WallTime::now();
}

// The subscription to sim/tick stays (see the constructor); ticks are ignored until Start.
void LockstepTicks::Stop() {
  ++generation_;  // deferred answers of before are void
  running_ = false;
  pending_.reset();
}

void LockstepTicks::Finish() { finished_ = true; }

// sim/tick only once every per-frame output of the pipeline is advertised: the simulator starts
// with its first subscriber, and no early frame may be lost. Once subscribed, it stays subscribed.
void LockstepTicks::OnPipelineCheck() {
  if (!running_ || tick_sub_) return;
  ros::master::V_TopicInfo advertised;
  ros::master::getTopics(advertised);
  std::string missing;
  for (const std::string& name : options_.pipeline_topics) {
    const std::string resolved = nh_.resolveName(name);
    bool found = false;
    for (const auto& info : advertised) found = found || info.name == resolved;
    if (!found) missing += " " + resolved;
  }
  const bool late = (ros::WallTime::now() - start_wall_).toSec() > options_.pipeline_wait_s;
  if (!missing.empty() && !late) return;
  if (!missing.empty()) {
    ROS_WARN("the pipeline is incomplete after %.0f s (nobody advertises%s): starting anyway, answering every "
             "tick at once (NOT lockstep: the flight will not repeat for a seed)",
             options_.pipeline_wait_s, missing.c_str());
    pipeline_complete_ = false;
  } else {
    ROS_INFO("pipeline ready: subscribing to %s, the simulator starts", topics::kSimTick);
  }
  last_tick_wall_ = ros::WallTime::now();
  tick_sub_ = nh_.subscribe<imav_msgs::SimTick>(topics::kSimTick, 10, [this](const imav_msgs::SimTickConstPtr& t) {
    std::lock_guard<std::mutex> lock(*mutex_);
    OnTick(t);
  });
}

void LockstepTicks::OnTick(const imav_msgs::SimTickConstPtr& tick) {
  if (!running_) return;
  if (finished_) {  // keep the simulator going until the launch is taken down
    ack_pub_.publish(tick);
    return;
  }
  if (tick->header.stamp.toSec() <= last_tick_) {  // a tick twice, or one from before: never a step again
    ROS_WARN_THROTTLE(5.0, "lockstep: ignoring a tick stamped %.3f, not after the last one (%.3f)",
                      tick->header.stamp.toSec(), last_tick_);
    return;
  }
  if (pending_) Answer();  // the simulator timed out waiting for the previous tick's answer: answer it now
  pending_ = tick;
  period_start_ = last_tick_;
  last_tick_ = tick->header.stamp.toSec();
  last_tick_wall_ = ros::WallTime::now();
  if (!pipeline_complete_) {
    Answer();
  } else if (!tick->image_published || !frames_expected_) {
    AnswerAfterQueued(tick);
  } else if (Through()) {
    Answer();
  }
}

// Answered after the callbacks already queued: those of the period's data, which came before the tick.
void LockstepTicks::AnswerAfterQueued(const imav_msgs::SimTickConstPtr& tick) {
  queue_->addCallback(boost::make_shared<QueuedCall>([this, tick, generation = generation_] {
    std::lock_guard<std::mutex> lock(*mutex_);
    if (generation == generation_ && pending_ == tick) Answer();
  }), QueueId());
}

// The pending tick's image has come through the pipeline: the frame it names, or, from a simulator
// that names none, a frame stamped within its period.
bool LockstepTicks::Through() const {
  if (!pending_ || !pending_->image_published) return false;
  if (!pending_->image_stamp.isZero()) return newest_frame_ >= pending_->image_stamp.toSec();
  return newest_frame_ > period_start_;
}

void LockstepTicks::FrameThrough(double stamp) {
  if (stamp > newest_frame_) newest_frame_ = stamp;
  if (running_ && pipeline_complete_ && Through()) Answer();
}

void LockstepTicks::SetFramesExpected(bool expected) {
  if (expected == frames_expected_) return;
  frames_expected_ = expected;
  if (!expected && pending_ && !Through()) AnswerAfterQueued(pending_);
}

void LockstepTicks::Answer() {
  const imav_msgs::SimTickConstPtr tick = pending_;
  pending_.reset();
  step_(tick->header.stamp);
  if (running_) ack_pub_.publish(tick);
}

void LockstepTicks::OnWatchdog() {
  if (!running_ || finished_ || !tick_sub_ || stalled_) return;
  const double silent = (ros::WallTime::now() - last_tick_wall_).toSec();
  if (silent > options_.stall_timeout_s) {
    stalled_ = true;
    on_stall_("no " + std::string(topics::kSimTick) + " for " + std::to_string(static_cast<int>(silent)) +
              " wall seconds: the simulator stalled");
  }
}

TimerSteps::TimerSteps(const ros::NodeHandle& nh, std::mutex* mutex, double rate_hz, StepFn step)
    : nh_(nh), mutex_(mutex), rate_hz_(rate_hz), step_(std::move(step)) {
  // Runs as long as the source lives (see LockstepTicks' constructor); steps while running_.
  timer_ = nh_.createTimer(ros::Duration(1.0 / rate_hz_), [this](const ros::TimerEvent& e) {
    std::lock_guard<std::mutex> lock(*mutex_);
    // One step per distinct time (sim time may stand still, or go back after a reset), and none
    // right after a frame's step.
    if (!running_ || e.current_real == last_) return;
    if (e.current_real > last_ && (e.current_real - last_).toSec() < 0.5 / rate_hz_) return;
    last_ = e.current_real;
    step_(e.current_real);
  });
}

void TimerSteps::FrameThrough(double /*stamp*/) {
  // A frame through the pipeline: step on it at once (its estimate is the newest), at most twice a
  // timer period; the timer goes on stepping when the frames stop.
  if (!running_) return;
  const ros::Time now = ros::Time::now();
  if (now <= last_ || (now - last_).toSec() < 0.5 / rate_hz_) return;
  last_ = now;
  step_(now);
}

std::string TimerSteps::Describe() const {
  return "its inputs (each frame through the pipeline) and its own timer at " +
         std::to_string(static_cast<int>(rate_hz_)) + " Hz of ROS time";
}

void TimerSteps::Start() {
  running_ = true;
  last_ = ros::Time();
}

void TimerSteps::Stop() { running_ = false; }

}  // namespace imav::mission
