// Sensor profiles: what the simulated drone's sensors and link are like, in one name.
//   ideal     every stream sampled at the instant it describes and delivered at once, the camera a
//             clean pinhole-plus-distortion renderer: the simulator as it has always been.
//   ardrone2  the Parrot AR.Drone 2.0 through the ardrone_autonomy driver, as published (each figure
//             and its source in sensor_profile.cc): every stream late and stamped on arrival, video
//             frames lost and sometimes frozen, commands acting about 100 ms after they are sent.
// A profile only sets defaults: the simulator's parameters override each effect on its own.
#pragma once

#include <string>

#include "imav_sim/sensor_link.h"
#include "imav_sim/simulator.h"

namespace imav::sim {

// Sets `config` and `link` to the profile's values for everything the profile decides; false
// with `error` for an unknown name.
bool ApplySensorProfile(const std::string& name, SimulatorConfig* config, LinkParams* link, std::string* error);

}  // namespace imav::sim
