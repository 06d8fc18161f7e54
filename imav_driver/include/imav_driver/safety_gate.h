// SafetyGate: what stands between the mission and the real drone's driver. The mission's commands
// (cmd_vel fractions, take-off, land) pass through it; it alone talks to the driver. ROS-free: time
// is a plain number of seconds of the wall clock, inputs are taken when they arrive.
//
// Rules, in order of precedence:
//   manual     anything on the manual command (a joystick, teleop) takes over at once: it is
//              forwarded and autonomy's commands are dropped until Release(); a manual stream that
//              falls silent for manual_timeout_s leaves the drone hovering (zero command). Manual
//              control overrides the failsafes below: a pilot who took over flies.
//   failsafe   latched for good (a new gate, the nodelet's ~reset, flies again): zero command and a
//              land request (again every land_repeat_s while navdata says the drone is in the
//              air); no take-off. Reasons:
//                geofence  the estimated position leaves the fence taken from the arena;
//                battery   navdata's battery below battery_floor percent;
//                watchdog  no image or no navdata for watchdog_s, and they have not come back
//                          after hover_s of hovering (meanwhile: zero command, "hold").
//   autonomy   otherwise the mission's commands pass. Its take-off passes only on the ground with
//              a checked calibration (CheckCalibration), fresh images and navdata, a position
//              estimate (so the EKF starts at rest) and enough battery; its land always passes.
//   reset      ardrone/reset (the driver's emergency toggle) is never sent while navdata says the
//              drone may be in the air, nor without fresh navdata.
#pragma once

#include <Eigen/Core>

#include <optional>
#include <string>

#include "imav_common/arena.h"

namespace imav::driver {

struct SafetyOptions {
  double watchdog_s = 1.0;        // no image or navdata for this long: hold (hover); above the
                                  // ardrone2 profile's video freezes (0.4 s seen in the SITL test)
  double hover_s = 2.0;           // hold this long; the streams still missing: land
  double battery_floor = 20.0;    // percent; below it in flight: land, on the ground: no take-off
  double manual_timeout_s = 0.5;  // a manual stream silent this long: hover
  double land_repeat_s = 1.0;     // a failsafe's land request is repeated this often while in flight
  double fence_margin = 2.0;      // m: the fence around the arena (GeofenceFromArena)
};
std::string ValidateOptions(const SafetyOptions& options);  // empty when usable

// The volume the drone may fly in, world frame (m).
struct Geofence {
  Eigen::Vector3d min, max;
  bool Contains(const Eigen::Vector3d& p) const;
};
// From the arena: behind the take-off point and beside the house by `margin`, up to the back wall
// inside the house and no higher than its roof.
Geofence GeofenceFromArena(const Arena& arena, double margin);

// A camera_info's calibration against its stream: empty when fx, fy, cx, cy are set and finite and
// its size is the images' size, else what is wrong.
struct Calibration {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
};
std::string CheckCalibration(const Calibration& calibration, int image_width, int image_height);

struct Command {  // cmd_vel's fractions: forward, left, up, yaw rate
  double x = 0, y = 0, z = 0, yaw = 0;
};

enum class SafetyMode { kAutonomous, kHold, kFailsafe, kManual };
const char* SafetyModeName(SafetyMode mode);

class SafetyGate {
 public:
  SafetyGate(const SafetyOptions& options, const Geofence& fence);

  // Inputs, as they arrive (t: wall s).
  void Navdata(double t, uint32_t driver_state, double battery_percent);
  void Image(double t);
  void Calibrated(const std::string& check);  // CheckCalibration's verdict on the stream
  void Position(double t, const Eigen::Vector3d& p_world);

  // The mission's requests: what to send the driver (nothing: dropped, with why()).
  std::optional<Command> Autonomy(double t, const Command& command);
  bool Takeoff(double t);
  bool Land(double t);
  // The pilot's command: always forwarded; autonomy stops until Release.
  Command Manual(double t, const Command& command);
  bool Release(std::string* message);
  bool Reset(double t, std::string* message);

  struct Actions {
    std::optional<Command> command;  // to send now
    bool land = false;
  };
  // Periodically (a few tens of Hz): the watchdog and the failsafes' own commands.
  Actions Tick(double t);

  SafetyMode mode() const { return mode_; }
  const std::string& reason() const { return reason_; }  // why the mode, or why the last refusal

 private:
  bool InFlight() const;
  bool Fresh(double t) const;
  void Trip(double t, const std::string& reason, Actions* actions);

  SafetyOptions options_;
  Geofence fence_;
  SafetyMode mode_ = SafetyMode::kAutonomous;
  std::string reason_ = "autonomous";
  std::string calibration_ = "no camera_info yet";
  bool have_navdata_ = false;
  uint32_t state_ = 0;
  double battery_ = 0.0;
  double last_navdata_ = -1e300, last_image_ = -1e300, last_manual_ = -1e300;
  double hold_since_ = 0.0, last_land_ = -1e300;
  bool outside_ = false, have_position_ = false;
};

}  // namespace imav::driver
