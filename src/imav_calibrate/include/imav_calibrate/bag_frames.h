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
  // The attitude priors: the drone's own roll and pitch in navdata (rotX, rotY: the firmware's
  // IMU-only estimate, independent of the camera) by default; or the EKF's, which fuses the very
  // camera being calibrated, so that a wrong lens biases it (a cy error drags its pitch).
  bool attitude_from_ekf = false;
  double navdata_attitude_sigma = 0.3 * 3.14159265358979 / 180.0;  // rad (assumed: no published figure)
  double min_attitude_sigma = 0.2 * 3.14159265358979 / 180.0;      // rad: floor of the EKF prior's sigma
  double max_attitude_gap = 0.05;  // s: an image without an attitude this close gets no prior
  // Simulated flights only, to judge a calibration: read the ground truth too. The camera's
  // origin in base_link places the true camera from the true body pose.
  bool read_truth = false;
  Eigen::Vector3d camera_in_base = Eigen::Vector3d::Zero();
};

struct BagFrames {
  std::vector<CalibrationFrame> frames;
  int images = 0;               // detection messages read
  int without_attitude = 0;     // images left out for want of an EKF pose near them
  int unknown_landmarks = 0;    // landmarks whose id the arena does not have
  // With read_truth: each frame's true camera position at its exposure (NaN where the bag has no
  // truth then), and every valid detected corner's error against the simulator's true corner
  // (pixels, u and v).
  std::vector<Eigen::Vector3d> camera_truth;
  std::vector<Eigen::Vector2d> corner_errors;
};

// Throws std::runtime_error naming the bag and what it lacks.
BagFrames ReadBagFrames(const std::string& bag_path, const Arena& arena, const BagOptions& options);

}  // namespace imav::calibrate
