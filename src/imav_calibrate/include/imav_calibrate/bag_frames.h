// A recorded flight's corners and attitudes, read from its bag, as the calibration's frames.
#pragma once

#include <string>
#include <vector>

#include "imav_calibrate/bundle.h"
#include "imav_common/arena.h"

namespace imav::calibrate {

struct BagOptions {
  std::string topic_prefix = "/";  // the namespace the stack was recorded under, with slashes
  int every = 1;                   // take one image in this many
  double image_delay = 0.0;        // s: the images' stamps are this late (a driver that stamps on arrival)
  double min_attitude_sigma = 0.2 * 3.14159265358979 / 180.0;  // rad: floor of the prior's sigma
  double max_attitude_gap = 0.05;  // s: an image without an EKF pose this close gets no prior
};

struct BagFrames {
  std::vector<CalibrationFrame> frames;
  int images = 0;               // detection messages read
  int without_attitude = 0;     // images left out for want of an EKF pose near them
  int unknown_landmarks = 0;    // landmarks whose id the arena does not have
};

// Throws std::runtime_error naming the bag and what it lacks.
BagFrames ReadBagFrames(const std::string& bag_path, const Arena& arena, const BagOptions& options);

}  // namespace imav::calibrate
