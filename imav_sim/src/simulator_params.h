// The simulator nodelet's parameters (private namespace), read once, logged as resolved and
// checked; config/simulator.yaml documents every key with its default.
#pragma once

#include <ros/node_handle.h>

#include <string>

#include "imav_sim/sensor_link.h"
#include "imav_sim/simulator.h"

namespace imav::sim {

struct NodeletSettings {
  std::string arena_file, camera_info_file, camera_mount_file;
  std::string sensor_profile = "ideal";  // sets the defaults below (imav_sim/sensor_profile.h)
  SimulatorConfig config;
  LinkParams link;
  FaultParams faults;
  bool lockstep = true;
  double real_time_factor = 1.0;   // free running: 1 = real time, 0 = as fast as possible
  double lockstep_timeout_s = 2.0; // wall seconds to wait for sim/ack before going on
  int command_latency_frames = 0;  // lockstep: 0, a tick's answer acts from that tick on; 1, from
                                   // the next one (the next period is simulated meanwhile)
  int tick_subscribers = 1;        // lockstep: listeners on sim/tick to wait for before the first period
                                   // (2 when a recorder must see the flight from its first tick)
  double startup_timeout_s = 20.0; // wall seconds to wait for them
  bool render = true;              // false: no images (corners, tick and all other topics still run)
  bool distractors = false;
};

// False with every problem named in `error`. `log` receives one line per resolved value.
bool ReadSettings(const ros::NodeHandle& pnh, NodeletSettings* settings, std::string* log, std::string* error);

}  // namespace imav::sim
