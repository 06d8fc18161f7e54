// imav::Module: the base of every nodelet of the stack, after Aerostack's DroneProcess. ROS glue
// only: a lifecycle with services, an alive signal and error reports; no algorithm.
//
// Lifecycle (the states of imav_msgs/ModuleAlive):
//   load     NOT_STARTED; Setup (once), then Configure; RUNNING and OnStart when ~auto_start
//            (default true).
//   ~start   NOT_STARTED or STOPPED -> RUNNING, then OnStart.
//   ~stop    RUNNING, RECOVERING or FAILED -> STOPPED (OnStop): inputs are dropped (TakeInput says
//            so) and nothing is published but the alive signal.
//   ~recover FAILED or RUNNING -> OnRecover decides: RUNNING, or RECOVERING until the module calls
//            Recovered() (the EKF waits for its next pose). A FAILED module still takes its
//            inputs; whether it uses them is its own affair.
//   ~reset   any state: the callbacks already queued for the module run first (a stopped module
//            drops them), then Configure rereads the run parameters and returns the module to its
//            initial state: RUNNING and OnStart with ~auto_start. A stack reset this way flies a
//            seed as a fresh launch does.
// The services (std_srvs/Trigger) are served on a thread of the module's own, and every hook runs
// under the module's mutex, which the subclass's callbacks hold too (Lock()): a service call from
// another module's callback on the manager's worker (the mission's ~recover of the EKF) happens
// between two of this module's callbacks, at the same point of the flight on every run.
//
// Alive signal: imav_msgs/ModuleAlive on modules/alive, every ~alive_period seconds of the stack's
// clock (0.25; sim time in simulation), and at once on every change of state. It comes from the
// module's work itself: TakeInput sends it when an input's stamp is a period past the last signal,
// so it keeps the stack's time exactly whatever the load; and from a timer on the module's own
// callback queue when no input comes. Both stop when that queue's thread stalls. A module whose
// work runs on a thread of its own (the simulator) calls Heartbeat from that thread instead of
// the timer. Errors:
// imav_msgs/ModuleError on modules/errors, at most once a wall second per code.
//
// Test-only faults, for the process monitor's tests (~fault, ~fault_at: the stack time it begins,
// both reread on reset): "freeze", the logic stops: from fault_at every input is counted, then
// dropped, and nothing is produced while the alive signal goes on; "stall", the thread stalls: the
// first input from fault_at blocks its callback until the nodelet is unloaded or ROS shuts down.
//
// A subclass implements Setup and Configure, calls TakeInput at the top of every input callback
// (holding Lock()), Produced after every output and Rejected for every refused input. A subclass
// with threads of its own calls StopServices() first in its destructor.
#pragma once

#include <imav_msgs/ModuleAlive.h>
#include <nodelet/nodelet.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace imav {

enum class ModuleState : uint8_t {
  kNotStarted = imav_msgs::ModuleAlive::NOT_STARTED,
  kRunning = imav_msgs::ModuleAlive::RUNNING,
  kStopped = imav_msgs::ModuleAlive::STOPPED,
  kFailed = imav_msgs::ModuleAlive::FAILED,
  kRecovering = imav_msgs::ModuleAlive::RECOVERING,
};
const char* ModuleStateName(ModuleState state);

class Module : public nodelet::Nodelet {
 public:
  ~Module() override;

 protected:
  // Once, from onInit, under Lock(): the parameters that never change, publishers, subscribers
  // (whose callbacks wait for the lock, so none runs before the module is RUNNING). False with
  // `error`: the module stays FAILED (its alive signal says why).
  virtual bool Setup(std::string* error) = 0;
  // After Setup and on every ~reset, under Lock(): reads the run parameters and puts the module in
  // its initial state (empty history, counters at zero). False with `error`: FAILED.
  virtual bool Configure(std::string* error) = 0;
  // Lifecycle hooks, under Lock(). OnStart: the work begins or resumes, once the module is RUNNING
  // (after load and ~reset with ~auto_start, and on ~start); OnStop: it pauses.
  virtual void OnStart() {}
  virtual void OnStop() {}
  // ~recover; `message` says what happens. Returns kRunning (the default), or kRecovering when the
  // module needs an input first and will call Recovered(), or kFailed when it cannot.
  virtual ModuleState OnRecover(std::string* message);

  // The module's mutex: held by every hook, and by the subclass in its callbacks.
  std::unique_lock<std::mutex> Lock() { return std::unique_lock<std::mutex>(mutex_); }
  std::mutex* mutex() { return &mutex_; }

  // At the top of an input callback (holding Lock()): counts the input stamped `stamp` and says
  // whether to process it: false when stopped, not started, or frozen by a test fault. A FAILED
  // module still takes its inputs, so that it can keep answering (the EKF says it is lost).
  bool TakeInput(const ros::Time& stamp);
  // The same for a side input, which the module needs but does not answer (a camera_info beside
  // the images): not counted, so that the monitor judges the outputs against the main inputs only.
  bool Accepting(const ros::Time& stamp);
  // An input refused as invalid: counted and reported (code, text) on modules/errors.
  void Rejected(const ros::Time& stamp, const std::string& code, const std::string& text);
  // An output stamped `stamp` was published.
  void Produced(const ros::Time& stamp);
  // Reports on modules/errors (throttled per code), without changing the state.
  void ReportError(const ros::Time& stamp, const std::string& code, const std::string& text);
  // State changes from the module itself (holding Lock()).
  void Fail(const std::string& code, const std::string& reason);
  void Recovered(const std::string& reason);  // RECOVERING or FAILED -> RUNNING

  // The private parameters this base reads (~auto_start, ~alive_period, ~fault, ~fault_at): known
  // to a subclass's ParamReader (param_reader.h).
  static std::vector<std::string> BaseParameters();

  ModuleState state() const { return state_.load(); }
  bool running() const { return state_.load() == ModuleState::kRunning; }

  // For modules whose work runs on a thread of their own: called from that thread with the stack's
  // time, publishes the alive signal when a period has passed since the last one. Call
  // UseOwnHeartbeat() in Setup to replace the timer.
  void UseOwnHeartbeat() { own_heartbeat_ = true; }
  void Heartbeat(const ros::Time& now);

  // Stops serving the lifecycle services and the alive timer; for subclasses with threads, first
  // thing in their destructor, so that no hook runs on a half-destroyed module.
  void StopServices();

 private:
  void onInit() final;
  bool Start(std::string* message);
  bool Stop(std::string* message);
  bool Recover(std::string* message);
  bool Reset(std::string* message);
  bool ConfigureModule(std::string* error);  // the base's own run parameters, then Configure
  void Begin(const std::string& reason);     // the initial state after Configure
  bool DrainQueue(double timeout_s);         // waits for the callbacks queued before the call
  void SetState(ModuleState state, const std::string& reason);
  void PublishAlive(const ros::Time& now);
  bool FaultActive(const ros::Time& stamp) const;
  bool Admit(const ros::Time& stamp, bool count);
  using Handler = bool (Module::*)(std::string*);
  ros::ServiceServer Serve(const std::string& name, Handler handler);

  std::mutex mutex_;
  std::atomic<ModuleState> state_{ModuleState::kNotStarted};
  std::string state_reason_ = "loading";
  std::mutex alive_mutex_;  // the alive signal's fields and publication
  bool set_up_ = false;
  bool auto_start_ = true;
  double alive_period_ = 0.25;
  bool own_heartbeat_ = false;
  ros::Time last_alive_;
  std::atomic<int64_t> last_input_ns_{0}, last_output_ns_{0};
  std::atomic<uint64_t> inputs_{0}, rejected_{0}, outputs_{0};
  std::string fault_;
  double fault_at_ = 0.0;
  std::atomic<bool> unloading_{false};
  std::mutex error_mutex_;
  std::map<std::string, std::chrono::steady_clock::time_point> error_logged_;
  ros::Publisher alive_pub_, error_pub_;
  ros::Timer alive_timer_;
  ros::CallbackQueue service_queue_;
  std::unique_ptr<ros::AsyncSpinner> service_spinner_;
  ros::ServiceServer start_srv_, stop_srv_, recover_srv_, reset_srv_;
};

}  // namespace imav
