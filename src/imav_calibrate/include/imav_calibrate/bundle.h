// Calibration of the front camera from a flight: bundle adjustment (Ceres) over the detected outer
// corners of the arena's frames, whose world positions the arena gives.
//
// Unknowns, with a weak prior around the nominal lens (bundle.cc): the intrinsics fx, fy, cx, cy
// and plumb_bob k1, k2, p1, p2 (k3 stays at its nominal value); the camera mount's roll and pitch
// (a rotation of front_camera_link in base_link); a rolling shutter's readout (each corner is seen
// from the pose its row's time gives, from the frame's measured motion); and every frame's body
// pose (position, roll, pitch, yaw), left free. Residuals: each corner's reprojection error over
// its sigma (Huber beyond a few sigmas), and each frame's roll and pitch against the drone's own
// attitude (navdata) at the image's time, over its sigma.
//
// Observability. The corners lie on one plane (the façade), eight at most per frame. Seen head-on,
// cy trades with pitch and fx, fy with depth. The attitude prior separates cy from the camera's
// pitch and the mount's pitch from the body's; frames at several distances, yaws and heights
// (the manoeuvre in docs/calibration.md) separate the focal lengths from depth and spread the corners
// over the image for the distortion. The mount's yaw is not observable while every frame's yaw is
// free: it stays at its nominal value, and the result says so.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "imav_common/camera_model.h"

namespace imav::calibrate {

struct CornerObservation {
  Eigen::Vector3d world;  // the corner in the world frame (arena)
  Eigen::Vector2d px;     // where the detector found it, raw image pixels
  double sigma_px = 0.0;  // its one-sigma uncertainty, as the detector reported it
};

struct CalibrationFrame {
  double stamp = 0.0;
  std::vector<CornerObservation> corners;
  // The body's roll and pitch at the image's time (radians, ZYX Euler angles of base_link in the
  // world) from the IMU-driven estimate, with one sigma; sigma <= 0: no prior for this frame.
  double roll = 0.0, pitch = 0.0, attitude_sigma = 0.0;
  // The body's motion at the image's time, for a rolling shutter (each row read at its own time):
  // angular velocity (rad/s, gyro) and velocity (m/s, navdata), both in base_link.
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
};

struct CalibrationOptions {
  bool estimate_distortion = true;   // k1, k2, p1, p2
  bool estimate_mount = true;        // the mount's roll and pitch (needs attitude priors)
  // A rolling shutter's readout (s from the first row's time to the last's), estimated from the
  // frames' motion, around 0 with this sigma; row v of an image is seen at its stamp plus
  // (v / (height - 1) - 0.5) * readout. Off: a global shutter.
  bool estimate_readout = true;
  double readout_prior_sigma = 0.05;
  double readout = 0.0;  // s: the readout's start (and its value when not estimated: a known sensor's)
  double huber_sigmas = 3.0;         // residuals beyond this many sigmas weigh linearly
  double max_initial_rms_px = 25.0;  // a frame whose pose alone leaves more (nominal lens) is dropped
  int min_corners = 5;               // per frame
  int max_iterations = 200;
  double max_sigma_px = 2.0;         // fx, fy, cx and cy all this well known: the result is well determined
};

struct ParameterEstimate {
  std::string name;   // fx fy cx cy k1 k2 p1 p2 mount_roll_deg mount_pitch_deg readout_ms
  double nominal = 0.0;
  double value = 0.0;
  double sigma = 0.0;  // one sigma, scaled by the fit's residual when that exceeds the detector's sigmas
};

struct CalibrationResult {
  CameraModel camera;  // the estimated lens (size and name as the nominal one)
  CameraMount mount;   // the estimated mount
  double readout = 0.0;  // s: the estimated rolling-shutter readout (0 with estimate_readout off)
  std::vector<ParameterEstimate> parameters;
  // Reprojection RMS per coordinate, pixels, over the corners used: with the nominal lens and mount
  // (each frame's pose fitted alone), and after the calibration.
  double rms_before_px = 0.0, rms_after_px = 0.0;
  double detector_sigma_rms_px = 0.0;  // RMS of the corners' reported sigmas
  double variance_factor = 1.0;        // chi2 / degrees of freedom of the final fit
  int frames_used = 0, frames_dropped = 0, corners_used = 0;
  std::vector<std::string> weak;  // what stays weakly observable, in words
  bool well_determined = false;   // fx, fy, cx, cy each known to max_sigma_px: else fly more varied views
};

// Throws std::invalid_argument naming what is wrong with the input (too few frames, bad sigmas).
CalibrationResult Calibrate(const CameraModel& nominal, const CameraMount& nominal_mount,
                            const std::vector<CalibrationFrame>& frames, const CalibrationOptions& options = {});

// The camera's pose (world_from_optical) from one frame's corners alone, through `camera`: IPPE
// (the corners are coplanar), refined by OpenCV's iterative PnP. False when it finds none.
bool SolveFramePose(const CameraModel& camera, const CalibrationFrame& frame, Eigen::Isometry3d* world_from_optical);

// Camera position RMS (m) of SolveFramePose through `camera` over the frames whose true camera
// position is finite (truth[i] for frames[i]); `used` (optional) counts them.
double PnpPositionRms(const CameraModel& camera, const std::vector<CalibrationFrame>& frames,
                      const std::vector<Eigen::Vector3d>& truth, int* used = nullptr);

// base_link in the world from ZYX Euler angles (roll about x, then pitch about y, then yaw about z).
Eigen::Matrix3d BodyRotation(double roll, double pitch, double yaw);
// Its inverse: roll, pitch, yaw of a rotation.
Eigen::Vector3d BodyAngles(const Eigen::Matrix3d& world_from_base);

}  // namespace imav::calibrate
