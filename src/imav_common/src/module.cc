#include "imav_common/ros/module.h"

#include <imav_msgs/ModuleError.h>

#include <boost/make_shared.hpp>
#include <future>
#include <thread>

#include "imav_common/names.h"
#include "imav_common/ros/queued_call.h"

namespace imav {

const char* ModuleStateName(ModuleState state) {
  switch (state) {
    case ModuleState::kNotStarted: return "not_started";
    case ModuleState::kRunning: return "running";
    case ModuleState::kStopped: return "stopped";
    case ModuleState::kFailed: return "failed";
    case ModuleState::kRecovering: return "recovering";
  }
  return "unknown";
}

namespace {

int64_t Nanoseconds(const ros::Time& t) { return static_cast<int64_t>(t.toNSec()); }

ros::Time FromNanoseconds(int64_t ns) {
  ros::Time t;
  t.fromNSec(static_cast<uint64_t>(ns));
  return t;
}

// max(atomic, value), lock-free.
void RaiseTo(std::atomic<int64_t>* a, int64_t value) {
  int64_t seen = a->load();
  while (value > seen && !a->compare_exchange_weak(seen, value)) {
  }
}

constexpr double kDrainTimeoutS = 5.0;

}  // namespace

Module::~Module() { StopServices(); }

void Module::StopServices() {
  unloading_ = true;
  alive_timer_.stop();
  if (service_spinner_) service_spinner_->stop();
  start_srv_.shutdown();
  stop_srv_.shutdown();
  recover_srv_.shutdown();
  reset_srv_.shutdown();
}

void Module::onInit() {
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  pnh.param("auto_start", auto_start_, true);
  pnh.param("alive_period", alive_period_, 0.25);
  alive_pub_ = nh.advertise<imav_msgs::ModuleAlive>(topics::kModuleAlive, 20);
  error_pub_ = nh.advertise<imav_msgs::ModuleError>(topics::kModuleErrors, 20);
  std::string error;
  // Under the lock throughout: a callback that Setup's subscriptions start early waits for RUNNING.
  auto lock = Lock();
  bool ok = alive_period_ > 0.0 && alive_period_ <= 0.5;
  if (!ok) error = "~alive_period must be in (0, 0.5] s (the alive signal runs at 2 Hz or more), got " +
                   std::to_string(alive_period_);
  if (ok) ok = set_up_ = Setup(&error);
  if (ok) ok = ConfigureModule(&error);
  if (!ok) {
    NODELET_FATAL("%s refuses to start: %s", getName().c_str(), error.c_str());
    Fail("setup_failed", error);
  } else {
    Begin("started at load");
  }
  lock.unlock();
  if (!own_heartbeat_) {
    alive_timer_ = nh.createTimer(ros::Duration(alive_period_), [this](const ros::TimerEvent&) {
      Heartbeat(ros::Time::now());
    });
  }
  // The services, on a thread of their own (see the header).
  start_srv_ = Serve("start", &Module::Start);
  stop_srv_ = Serve("stop", &Module::Stop);
  recover_srv_ = Serve("recover", &Module::Recover);
  reset_srv_ = Serve("reset", &Module::Reset);
  service_spinner_ = std::make_unique<ros::AsyncSpinner>(1, &service_queue_);
  service_spinner_->start();
}

ros::ServiceServer Module::Serve(const std::string& name, Handler handler) {
  ros::NodeHandle services(getPrivateNodeHandle());
  services.setCallbackQueue(&service_queue_);
  return services.advertiseService<std_srvs::Trigger::Request, std_srvs::Trigger::Response>(
      name, [this, name, handler](std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
        if (unloading_) {
          res.success = false;
          res.message = "unloading";
          return true;
        }
        res.success = (this->*handler)(&res.message);
        NODELET_INFO("~%s: %s: %s", name.c_str(), res.success ? "done" : "refused", res.message.c_str());
        return true;
      });
}

bool Module::Start(std::string* message) {
  auto lock = Lock();
  const ModuleState s = state();
  if (s == ModuleState::kRunning || s == ModuleState::kRecovering) {
    *message = std::string("already ") + ModuleStateName(s);
    return true;
  }
  if (s == ModuleState::kFailed) {
    *message = "failed (" + state_reason_ + "): use ~recover or ~reset";
    return false;
  }
  SetState(ModuleState::kRunning, "started by ~start");
  OnStart();
  *message = "running";
  return true;
}

bool Module::Stop(std::string* message) {
  auto lock = Lock();
  const ModuleState s = state();
  if (s == ModuleState::kStopped || s == ModuleState::kNotStarted) {
    *message = std::string("already ") + ModuleStateName(s);
    return true;
  }
  OnStop();
  SetState(ModuleState::kStopped, "stopped by ~stop");
  *message = "stopped: inputs are dropped, only the alive signal is published";
  return true;
}

std::vector<std::string> Module::BaseParameters() { return {"auto_start", "alive_period", "fault", "fault_at"}; }

ModuleState Module::OnRecover(std::string* message) {
  *message = "running again";
  return ModuleState::kRunning;
}

bool Module::Recover(std::string* message) {
  auto lock = Lock();
  const ModuleState s = state();
  if (s != ModuleState::kFailed && s != ModuleState::kRunning) {
    *message = std::string("nothing to recover from: ") + ModuleStateName(s);
    return false;
  }
  const ModuleState next = OnRecover(message);
  SetState(next, "~recover: " + *message);
  return next != ModuleState::kFailed;
}

bool Module::Reset(std::string* message) {
  if (!set_up_) {
    *message = "the module never set up (" + state_reason_ + "): reload it";
    return false;
  }
  // Everything queued before the reset goes through the old state first (dropped when stopped).
  if (!DrainQueue(kDrainTimeoutS)) {
    *message = "the module's callback queue did not drain within 5 s (a callback is stuck)";
    ReportError(ros::Time::now(), "reset_failed", *message);
    return false;
  }
  auto lock = Lock();
  std::string error;
  if (!ConfigureModule(&error)) {
    *message = "reset failed: " + error;
    Fail("reset_failed", *message);
    return false;
  }
  Begin("reset");
  *message = std::string("reset: ") + ModuleStateName(state());
  return true;
}

// After load and reset: RUNNING, then the work begins (the simulator's thread sees RUNNING at once);
// or NOT_STARTED without ~auto_start.
void Module::Begin(const std::string& reason) {
  if (!auto_start_) {
    SetState(ModuleState::kNotStarted, reason + "; waiting for ~start");
    return;
  }
  SetState(ModuleState::kRunning, reason);
  OnStart();
}

bool Module::ConfigureModule(std::string* error) {
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  pnh.param<std::string>("fault", fault_, "");
  pnh.param("fault_at", fault_at_, 0.0);
  if (!fault_.empty() && fault_ != "freeze" && fault_ != "stall") {
    *error = "~fault must be empty, freeze or stall (a test-only fault), got '" + fault_ + "'";
    return false;
  }
  if (!fault_.empty()) {
    NODELET_WARN("TEST FAULT: %s from t = %.3f s of the stack's clock", fault_.c_str(), fault_at_);
  }
  last_input_ns_ = 0;
  last_output_ns_ = 0;
  inputs_ = 0;
  rejected_ = 0;
  outputs_ = 0;
  {
    std::lock_guard<std::mutex> lock(alive_mutex_);
    last_alive_ = ros::Time();
  }
  return Configure(error);
}

bool Module::DrainQueue(double timeout_s) {
  auto done = std::make_shared<std::promise<void>>();
  std::future<void> drained = done->get_future();
  getNodeHandle().getCallbackQueue()->addCallback(boost::make_shared<QueuedCall>([done] { done->set_value(); }));
  return drained.wait_for(std::chrono::duration<double>(timeout_s)) == std::future_status::ready;
}

bool Module::FaultActive(const ros::Time& stamp) const {
  return !fault_.empty() && stamp.toSec() >= fault_at_;
}

bool Module::TakeInput(const ros::Time& stamp) { return Admit(stamp, true); }

bool Module::Accepting(const ros::Time& stamp) { return Admit(stamp, false); }

bool Module::Admit(const ros::Time& stamp, bool count) {
  if (FaultActive(stamp)) {
    if (fault_ == "stall") {
      NODELET_WARN_ONCE("TEST FAULT: stalling this thread from t = %.3f s", stamp.toSec());
      while (!unloading_ && ros::ok()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
      return false;
    }
    if (count) {  // freeze: taken, then nothing comes of it
      ++inputs_;
      RaiseTo(&last_input_ns_, Nanoseconds(stamp));
    }
    Heartbeat(stamp);
    return false;
  }
  const ModuleState s = state();
  if (s == ModuleState::kStopped || s == ModuleState::kNotStarted) return false;
  // The alive signal goes out before this input is counted: sent after it, it would show the
  // input without the output its caller is about to produce, and after a gap in the inputs (a
  // video freeze) longer than the monitor's output timeout, that reads as outputs that stopped.
  Heartbeat(stamp);
  if (count) {
    ++inputs_;
    RaiseTo(&last_input_ns_, Nanoseconds(stamp));
  }
  return true;
}

void Module::Rejected(const ros::Time& stamp, const std::string& code, const std::string& text) {
  ++rejected_;
  ReportError(stamp, code, text);
}

void Module::Produced(const ros::Time& stamp) {
  ++outputs_;
  RaiseTo(&last_output_ns_, Nanoseconds(stamp));
}

void Module::ReportError(const ros::Time& stamp, const std::string& code, const std::string& text) {
  {
    std::lock_guard<std::mutex> lock(error_mutex_);
    const auto now = std::chrono::steady_clock::now();
    auto it = error_logged_.find(code);
    if (it != error_logged_.end() && now - it->second < std::chrono::seconds(1)) return;
    error_logged_[code] = now;
  }
  auto msg = boost::make_shared<imav_msgs::ModuleError>();
  msg->header.stamp = stamp;
  msg->module = getName();
  msg->code = code;
  msg->text = text;
  error_pub_.publish(msg);
}

void Module::Fail(const std::string& code, const std::string& reason) {
  ReportError(ros::Time::now(), code, reason);
  SetState(ModuleState::kFailed, reason);
}

void Module::Recovered(const std::string& reason) {
  const ModuleState s = state();
  if (s == ModuleState::kRecovering || s == ModuleState::kFailed) SetState(ModuleState::kRunning, reason);
}

void Module::SetState(ModuleState state, const std::string& reason) {
  {
    std::lock_guard<std::mutex> lock(alive_mutex_);
    state_ = state;
    state_reason_ = reason;
  }
  PublishAlive(ros::Time::now());
}

void Module::Heartbeat(const ros::Time& now) {
  bool due;
  {
    std::lock_guard<std::mutex> lock(alive_mutex_);
    // Due a tenth of a period early, so that a timer's jitter never skips a period; a stamp more
    // than a second before the last signal: the clock went back (a simulator reset).
    const double since = (now - last_alive_).toSec();
    due = last_alive_.isZero() || since >= 0.9 * alive_period_ || since < -1.0;
  }
  if (due) PublishAlive(now);
}

void Module::PublishAlive(const ros::Time& now) {
  auto msg = boost::make_shared<imav_msgs::ModuleAlive>();
  {
    std::lock_guard<std::mutex> lock(alive_mutex_);
    last_alive_ = now;
    msg->state = static_cast<uint8_t>(state_.load());
    msg->state_reason = state_reason_;
  }
  msg->header.stamp = now;
  msg->module = getName();
  msg->period = static_cast<float>(alive_period_);
  msg->last_input = FromNanoseconds(last_input_ns_);
  msg->last_output = FromNanoseconds(last_output_ns_);
  msg->inputs_processed = inputs_;
  msg->inputs_rejected = rejected_;
  msg->outputs = outputs_;
  alive_pub_.publish(msg);
}

}  // namespace imav
