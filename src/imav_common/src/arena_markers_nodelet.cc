// Publishes the arena (param ~arena_file) once, latched, as rviz markers on arena/markers. A module
// (imav_common/ros/module.h): ~reset rereads the file and publishes it again.
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>

#include "imav_common/arena_markers.h"
#include "imav_common/names.h"
#include "imav_common/ros/module.h"
#include "imav_common/ros/param_reader.h"

namespace imav {

class ArenaMarkersNodelet : public Module {
  bool Setup(std::string*) override {
    publisher_ = getNodeHandle().advertise<visualization_msgs::MarkerArray>(topics::kArenaMarkers, 1, true);
    return true;
  }

  bool Configure(std::string* error) override {
    ParamReader params(getPrivateNodeHandle(), BaseParameters());
    std::string path;
    params.Require("arena_file", &path);
    if (!(*error = params.Finish(getName())).empty()) {
      *error += "~arena_file must name the arena YAML (imav_common/config/arena.yaml)";
      return false;
    }
    try {
      const Arena arena = LoadArena(path);
      publisher_.publish(ArenaMarkers(arena));
      Produced(ros::Time::now());
      NODELET_INFO("arena from %s: %zu solids", path.c_str(), arena.solids.size());
    } catch (const ArenaError& e) {
      *error = e.what();
      return false;
    }
    return true;
  }

  ros::Publisher publisher_;
};

}  // namespace imav

PLUGINLIB_EXPORT_CLASS(imav::ArenaMarkersNodelet, nodelet::Nodelet)
