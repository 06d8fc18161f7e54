// nodelet_stack: a nodelet manager that loads its own nodelets, listed in ~nodelets, in order:
//   <node pkg="imav_common" type="nodelet_stack" name="imav_manager">
//     <rosparam param="nodelets">[{name: detector, type: imav_detector/Detector}, ...]</rosparam>
// An entry may remap the nodelet's topics, as <remap> does for `nodelet load`:
//   {name: ekf, type: imav_ekf/Ekf, remap: {ardrone/navdata: adapter/navdata}}
// Each nodelet reads its private parameters under /<name>/, as one loaded by `nodelet load` would.
// Why not `nodelet load`: every loader is a process of its own, and with sim time each subscribes
// to /clock, which the simulator publishes at the IMU's rate (in a `perf record` of one mission the
// seven loaders took 18 % of all CPU samples, the manager 61 %). The manager still offers the
// usual services, so `nodelet load X imav_manager` and `nodelet unload` work on it as on any
// manager. Exits with 3 on a bad list, 4 when a nodelet does not load.
#include <nodelet/loader.h>
#include <ros/names.h>
#include <ros/ros.h>

#include <string>
#include <vector>

namespace {

struct Entry {
  std::string name, type;
  ros::M_string remap;  // from -> to, names relative to the manager's namespace
};

// The ~nodelets list, or false with `error` naming what is wrong.
bool ReadEntries(const ros::NodeHandle& pnh, std::vector<Entry>* entries, std::string* error) {
  XmlRpc::XmlRpcValue list;
  if (!pnh.getParam("nodelets", list)) return *error = "~nodelets is not set", false;
  if (list.getType() != XmlRpc::XmlRpcValue::TypeArray || list.size() == 0) {
    return *error = "~nodelets must be a non-empty list of {name: ..., type: pkg/Class}", false;
  }
  for (int i = 0; i < list.size(); ++i) {
    XmlRpc::XmlRpcValue& item = list[i];
    const std::string where = "~nodelets[" + std::to_string(i) + "]";
    if (item.getType() != XmlRpc::XmlRpcValue::TypeStruct || !item.hasMember("name") || !item.hasMember("type") ||
        item["name"].getType() != XmlRpc::XmlRpcValue::TypeString ||
        item["type"].getType() != XmlRpc::XmlRpcValue::TypeString) {
      return *error = where + " must be {name: <string>, type: <pkg/Class>}", false;
    }
    Entry e{static_cast<std::string>(item["name"]), static_cast<std::string>(item["type"]), {}};
    if (item.hasMember("remap")) {
      XmlRpc::XmlRpcValue& remap = item["remap"];
      if (remap.getType() != XmlRpc::XmlRpcValue::TypeStruct) {
        return *error = where + ".remap must be a map {from: to, ...}", false;
      }
      for (auto it = remap.begin(); it != remap.end(); ++it) {
        if (it->second.getType() != XmlRpc::XmlRpcValue::TypeString) {
          return *error = where + ".remap." + it->first + " must be a topic name", false;
        }
        e.remap[it->first] = static_cast<std::string>(it->second);
      }
    }
    std::string why;
    if (!ros::names::validate(e.name, why) || e.name.empty()) {
      return *error = where + ": '" + e.name + "' is not a valid ROS name" + (why.empty() ? "" : ": " + why), false;
    }
    const size_t slash = e.type.find('/');
    if (slash == std::string::npos || slash == 0 || slash + 1 == e.type.size() ||
        e.type.find('/', slash + 1) != std::string::npos) {
      return *error = where + ": type must be of the form pkg/Class, got '" + e.type + "'", false;
    }
    entries->push_back(e);
  }
  return true;
}

}  // namespace

// Exit statuses, apart from rosrun's own.
constexpr int kBadList = 3;
constexpr int kLoadFailed = 4;

int main(int argc, char** argv) {
  ros::init(argc, argv, "nodelet_stack");
  ros::NodeHandle nh, pnh("~");
  std::vector<Entry> entries;
  std::string error;
  if (!ReadEntries(pnh, &entries, &error)) {
    ROS_FATAL("nodelet_stack: %s", error.c_str());
    return kBadList;
  }
  nodelet::Loader loader;  // with the manager's services; reads ~num_worker_threads
  for (const Entry& e : entries) {
    const std::string name = nh.resolveName(e.name);
    ros::M_string remap;
    for (const auto& [from, to] : e.remap) remap[nh.resolveName(from, false)] = nh.resolveName(to, false);
    if (!loader.load(name, e.type, remap, std::vector<std::string>())) {
      ROS_FATAL("nodelet_stack: could not load %s (%s); see the messages above", name.c_str(), e.type.c_str());
      return kLoadFailed;
    }
    ROS_INFO("nodelet_stack: loaded %s (%s)", name.c_str(), e.type.c_str());
    for (const auto& [from, to] : remap) ROS_INFO("nodelet_stack:   %s remapped to %s", from.c_str(), to.c_str());
  }
  ros::spin();
  return 0;
}
