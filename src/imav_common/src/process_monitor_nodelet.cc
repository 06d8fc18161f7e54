// imav_common/ProcessMonitor: watches the alive signals of the modules the launch declares and
// publishes the stack's health (imav_common/process_monitor.h says how each module is judged).
//
// In:  modules/alive (imav_msgs/ModuleAlive).
// Out: modules/health (imav_msgs/StackHealth) every 1/~rate s of the stack's clock and at once when
//      a module's level changes; /diagnostics (diagnostic_msgs/DiagnosticArray, one status per
//      module, as rqt_robot_monitor and rostopic show it) every 1/~rate s.
// Service ~reset_stack (std_srvs/Trigger): resets the whole stack for a new flight with the
//      parameters now on the server: ~stop on the sources (~reset_sources, default [simulator]),
//      then on every other module in the declared order; ~reset on those, then on the sources, which
//      start them again.
// Parameters (imav::ParamReader): ~modules (names; default the manager's ~nodelets list without this nodelet),
//      ~late_periods (3), ~silent_wall_s (3), ~output_timeout_s (0.5), ~output_timeouts ({name: s}),
//      ~rate (2 Hz), ~reset_sources ([simulator]).
// Everything runs on callback queues and threads of its own, outside the manager's worker: a
// callback stuck there does not freeze the monitor (it is what the monitor must see).
#include <diagnostic_msgs/DiagnosticArray.h>
#include <imav_msgs/ModuleAlive.h>
#include <imav_msgs/StackHealth.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>

#include <boost/make_shared.hpp>
#include <chrono>
#include <memory>
#include <mutex>

#include "imav_common/names.h"
#include "imav_common/process_monitor.h"
#include "imav_common/ros/param_reader.h"

namespace imav {
namespace {

double WallNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string Bare(const std::string& name) { return !name.empty() && name[0] == '/' ? name.substr(1) : name; }

}  // namespace

class ProcessMonitorNodelet : public nodelet::Nodelet {
 public:
  ~ProcessMonitorNodelet() override {
    if (reset_spinner_) reset_spinner_->stop();
    if (spinner_) spinner_->stop();
  }

 private:
  void onInit() override {
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    ParamReader params(pnh);
    std::vector<std::string> names;
    const bool listed = params.Has("modules");
    params.Get("modules", &names);
    MonitorOptions options;
    options.output_timeout_s = 0.5;  // 15 camera frames
    params.Get("late_periods", &options.late_periods);
    params.Get("silent_wall_s", &options.silent_wall_s);
    params.Get("output_timeout_s", &options.output_timeout_s);
    std::map<std::string, double> timeouts;
    params.Get("output_timeouts", &timeouts);
    for (const auto& [name, timeout] : timeouts) options.output_timeout_by_module[Resolve(name)] = timeout;
    double rate = 2.0;
    params.Get("rate", &rate);
    std::vector<std::string> sources{"simulator"};
    params.Get("reset_sources", &sources);
    std::string error = params.Finish(getName());
    if (error.empty() && listed && names.empty()) error = "~modules must be a non-empty list of names";
    if (error.empty() && !listed) error = ReadManagerList(&names);
    if (error.empty()) error = ValidateMonitorOptions(options);
    if (error.empty() && !(rate > 0.0)) error = "~rate must be > 0";
    if (!error.empty()) {
      NODELET_FATAL("process monitor refuses to start: %s", error.c_str());
      return;
    }
    std::vector<std::string> resolved;
    std::string list;
    for (const std::string& n : names) {
      resolved.push_back(Resolve(n));
      list += " " + resolved.back();
    }
    for (const std::string& s : sources) {
      const std::string r = Resolve(s);
      if (std::find(resolved.begin(), resolved.end(), r) != resolved.end()) sources_.push_back(r);
    }
    monitor_ = std::make_unique<ProcessMonitor>(resolved, options);
    NODELET_INFO("process monitor:%s; late after %.0f periods or %.1f wall s, outputs after %.2f s", list.c_str(),
                 options.late_periods, options.silent_wall_s, options.output_timeout_s);

    ros::NodeHandle nh(getNodeHandle());
    nh.setCallbackQueue(&queue_);
    health_pub_ = nh.advertise<imav_msgs::StackHealth>(topics::kModuleHealth, 10, true);
    diagnostics_pub_ = nh.advertise<diagnostic_msgs::DiagnosticArray>(topics::kDiagnostics, 10);
    alive_sub_ = nh.subscribe(topics::kModuleAlive, 200, &ProcessMonitorNodelet::OnAlive, this,
                              ros::TransportHints().tcpNoDelay());
    timer_ = nh.createTimer(ros::Duration(1.0 / rate), [this](const ros::TimerEvent&) { Publish(true); });
    // Lateness counts in wall time too (a stall in lockstep slows the clock itself).
    wall_timer_ = nh.createWallTimer(ros::WallDuration(0.1), [this](const ros::WallTimerEvent&) { Publish(false); });
    spinner_ = std::make_unique<ros::AsyncSpinner>(1, &queue_);
    spinner_->start();

    ros::NodeHandle services(pnh);
    services.setCallbackQueue(&reset_queue_);
    reset_srv_ = services.advertiseService("reset_stack", &ProcessMonitorNodelet::OnResetStack, this);
    reset_spinner_ = std::make_unique<ros::AsyncSpinner>(1, &reset_queue_);
    reset_spinner_->start();
  }

  std::string Resolve(const std::string& name) { return getNodeHandle().resolveName(name); }

  // Without ~modules: the manager's ~nodelets list (nodelet_stack's) without this nodelet.
  std::string ReadManagerList(std::vector<std::string>* names) {
    XmlRpc::XmlRpcValue list;
    const std::string key = ros::this_node::getName() + "/nodelets";
    if (!ros::param::get(key, list) || list.getType() != XmlRpc::XmlRpcValue::TypeArray) {
      return "~modules is not set and " + key + " is no nodelet list";
    }
    for (int i = 0; i < list.size(); ++i) {
      if (list[i].getType() != XmlRpc::XmlRpcValue::TypeStruct || !list[i].hasMember("name")) continue;
      const std::string name = static_cast<std::string>(list[i]["name"]);
      if (Resolve(name) != getName()) names->push_back(name);
    }
    return names->empty() ? key + " names no module but the monitor" : "";
  }

  void OnAlive(const imav_msgs::ModuleAliveConstPtr& msg) {
    AliveReport r;
    r.module = msg->module;
    r.state = msg->state;
    r.state_reason = msg->state_reason;
    r.stamp = msg->header.stamp.toSec();
    r.period = msg->period;
    r.last_input = msg->last_input.toSec();
    r.last_output = msg->last_output.toSec();
    r.inputs = msg->inputs_processed;
    r.rejected = msg->inputs_rejected;
    r.outputs = msg->outputs;
    bool known;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      known = monitor_->OnAlive(r, WallNow());
    }
    if (!known) {
      NODELET_WARN_ONCE("alive signal of '%s', which the launch does not declare: ignored", msg->module.c_str());
      return;
    }
    Publish(false);
  }

  // Judges every module; publishes the health when a level changed, or always when `periodic`
  // (then with the diagnostics).
  void Publish(bool periodic) {
    const ros::Time now = ros::Time::now();
    auto health = boost::make_shared<imav_msgs::StackHealth>();
    bool changed = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const std::vector<ModuleVerdict> verdicts = monitor_->Judge(now.toSec(), WallNow());
      health->header.stamp = now;
      health->healthy = true;
      for (const ModuleVerdict& v : verdicts) {
        imav_msgs::ModuleHealth m;
        m.module = v.module;
        m.level = static_cast<uint8_t>(v.level);
        m.state = v.state;
        m.message = v.message;
        m.last_alive = ros::Time(std::max(0.0, v.last_alive));
        health->healthy = health->healthy && v.level == HealthLevel::kOk;
        auto& before = levels_[v.module];
        if (before != v.level) {
          changed = true;
          if (v.level == HealthLevel::kError) {
            NODELET_WARN("module %s: %s", v.module.c_str(), v.message.c_str());
          } else if (before == HealthLevel::kError) {
            NODELET_INFO("module %s: %s again (%s)", v.module.c_str(), HealthLevelName(v.level), v.message.c_str());
          }
          before = v.level;
        }
        health->modules.push_back(m);
      }
    }
    if (changed || periodic) health_pub_.publish(health);
    if (periodic) diagnostics_pub_.publish(ToDiagnostics(*health));
  }

  static diagnostic_msgs::DiagnosticArrayPtr ToDiagnostics(const imav_msgs::StackHealth& health) {
    auto array = boost::make_shared<diagnostic_msgs::DiagnosticArray>();
    array->header = health.header;
    for (const imav_msgs::ModuleHealth& m : health.modules) {
      diagnostic_msgs::DiagnosticStatus s;
      s.level = static_cast<int8_t>(m.level);
      s.name = "imav: " + Bare(m.module);
      s.hardware_id = "imav_stack";
      s.message = m.message;
      diagnostic_msgs::KeyValue state, alive;
      state.key = "state";
      state.value = std::to_string(m.state);
      alive.key = "last_alive";
      alive.value = std::to_string(m.last_alive.toSec());
      s.values = {state, alive};
      array->status.push_back(s);
    }
    return array;
  }

  bool Call(const std::string& module, const std::string& service, std::string* failures) {
    std_srvs::Trigger srv;
    const std::string name = module + "/" + service;
    if (!ros::service::call(name, srv) || !srv.response.success) {
      *failures += " " + name + " (" + (srv.response.message.empty() ? "no answer" : srv.response.message) + ")";
      return false;
    }
    return true;
  }

  bool OnResetStack(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    std::vector<std::string> others;
    for (const std::string& m : monitor_->modules()) {
      if (std::find(sources_.begin(), sources_.end(), m) == sources_.end()) others.push_back(m);
    }
    std::string failures;
    for (const std::string& m : sources_) Call(m, "stop", &failures);
    for (const std::string& m : others) Call(m, "stop", &failures);
    for (const std::string& m : others) Call(m, "reset", &failures);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      monitor_->Clear();
      levels_.clear();
    }
    for (const std::string& m : sources_) Call(m, "reset", &failures);
    res.success = failures.empty();
    res.message = res.success ? "every module reset" : "failed:" + failures;
    if (res.success) {
      NODELET_INFO("reset_stack: %s", res.message.c_str());
    } else {
      NODELET_ERROR("reset_stack: %s", res.message.c_str());
    }
    return true;
  }

  std::mutex mutex_;
  std::unique_ptr<ProcessMonitor> monitor_;
  std::map<std::string, HealthLevel> levels_;
  std::vector<std::string> sources_;
  ros::CallbackQueue queue_, reset_queue_;
  std::unique_ptr<ros::AsyncSpinner> spinner_, reset_spinner_;
  ros::Publisher health_pub_, diagnostics_pub_;
  ros::Subscriber alive_sub_;
  ros::Timer timer_;
  ros::WallTimer wall_timer_;
  ros::ServiceServer reset_srv_;
};

}  // namespace imav

PLUGINLIB_EXPORT_CLASS(imav::ProcessMonitorNodelet, nodelet::Nodelet)
