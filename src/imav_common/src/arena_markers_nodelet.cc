// Publishes the arena (param ~arena_file) once, latched, as rviz markers on arena/markers.
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>

#include "imav_common/arena_markers.h"
#include "imav_common/names.h"

namespace imav {

class ArenaMarkersNodelet : public nodelet::Nodelet {
  void onInit() override {
    std::string path;
    if (!getPrivateNodeHandle().getParam("arena_file", path)) {
      NODELET_FATAL("~arena_file is not set: it must name the arena YAML (imav_common/config/arena.yaml)");
      return;
    }
    try {
      const Arena arena = LoadArena(path);
      publisher_ = getNodeHandle().advertise<visualization_msgs::MarkerArray>(topics::kArenaMarkers, 1, true);
      publisher_.publish(ArenaMarkers(arena));
      NODELET_INFO("arena from %s: %zu solids", path.c_str(), arena.solids.size());
    } catch (const ArenaError& e) {
      NODELET_FATAL("%s", e.what());
    }
  }

  ros::Publisher publisher_;
};

}  // namespace imav

PLUGINLIB_EXPORT_CLASS(imav::ArenaMarkersNodelet, nodelet::Nodelet)
