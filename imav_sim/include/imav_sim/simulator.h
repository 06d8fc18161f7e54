// The whole simulated AR.Drone: physics, on-board controller, sensors and camera, stepped at a fixed
// physics rate, each sensor firing on its own integer schedule. The same seed and the same sequence
// of calls give the same outputs bit for bit. ROS-free: time is double seconds from 0.
//
// The unit of work is the camera period (RunPeriod): physics up to and including the next camera
// instant, with every sample that fell due in it, then the frame (rendered when a renderer is given,
// always with its ground-truth corners). The camera stops after camera_cut_time.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <limits>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "imav_common/arena.h"
#include "imav_common/camera_model.h"
#include "imav_sim/airframe.h"
#include "imav_sim/body_state.h"
#include "imav_sim/corner_truth.h"
#include "imav_sim/firmware.h"
#include "imav_sim/physics.h"
#include "imav_sim/rate_schedule.h"
#include "imav_sim/renderer.h"
#include "imav_sim/sensors.h"

namespace imav::sim {

struct SimulatorConfig {
  AirframeParams airframe;
  FirmwareParams firmware;
  ImuParams imu;
  SonarParams sonar;
  NavdataParams navdata;
  RenderSettings render;
  double physics_rate = 1000.0;       // Hz, fixed ODE step
  double camera_rate = 30.0;          // Hz: also the lockstep period
  double ground_truth_rate = 100.0;   // Hz
  double camera_cut_time = std::numeric_limits<double>::infinity();  // s: no images after this
  Eigen::Vector3d start_position = Eigen::Vector3d::Zero();  // base_link; z below the hull's half height: on the floor
  double start_yaw = 0.0;             // rad
  uint64_t seed = 1;
  bool develop_later = false;  // frames are drawn in RunPeriod and their images made by Develop
  double command_latency = 0.0;  // s from a request (Submit) to the firmware acting on it
};

// A request to the on-board firmware (the driver's cmd_vel, takeoff, land, reset).
struct FirmwareRequest {
  enum class Kind { kCommand, kTakeoff, kLand, kReset } kind = Kind::kCommand;
  VelocityCommand command;  // kCommand: sanitised (SanitiseCommand)
};

// Empty when usable, else what is wrong (names the field).
std::string ValidateConfig(const SimulatorConfig& config);

struct GroundTruthSample {
  double stamp = 0.0;
  BodyState state;
};

struct CollisionEvent {
  double stamp = 0.0;
  uint32_t count = 0;          // collisions so far in this flight
  std::string with;            // "ground", "wall", "roof", "door_frame", "window_frame"
  std::string solid;           // the arena solid's name
  double impact_speed = 0.0;   // m/s along the contact normal
  bool crashed = false;
};

struct CameraFrame {
  double stamp = 0.0;                    // exposure mid-time
  uint64_t index = 0;                    // 1, 2, ...
  Eigen::Isometry3d optical_in_world = Eigen::Isometry3d::Identity();  // true pose at `stamp`
  std::vector<LandmarkTruth> corners;
  bool rendered = false;
  std::vector<uint8_t> rgb;              // width * height * 3, rows top-down, when rendered (and developed)
  bool undeveloped = false;              // develop_later: drawn, the image still to be made
  int slot = 0;                          // the renderer's buffer that holds it
  uint64_t noise_seed = 0;
  std::string render_error;              // why not rendered, when a renderer was given
};

// Everything one RunPeriod produced, in time order within each kind.
struct PeriodOutput {
  double end = 0.0;  // the camera instant that ended the period
  std::vector<ImuSample> imu;
  std::vector<NavdataSample> navdata;
  std::vector<SonarSample> sonar;
  std::vector<GroundTruthSample> ground_truth;
  std::vector<CollisionEvent> collisions;
  std::vector<std::string> notices;     // state changes, in words
  bool has_frame = false;               // false once the camera is cut
  CameraFrame frame;
  void Clear();
};

class Simulator {
 public:
  // `renderer` may be null: frames then carry the ground-truth corners only.
  Simulator(const Arena& arena, const CameraModel& camera, const CameraMount& mount, const SimulatorConfig& config,
            std::unique_ptr<Renderer> renderer);
  ~Simulator();

  // Commands, applied from the next physics step on. SetCommand takes a sanitised command
  // (SanitiseCommand).
  void SetCommand(const VelocityCommand& command) { firmware_.SetCommand(command); }
  RequestResult Takeoff() { return firmware_.Takeoff(physics_.State()); }
  RequestResult Land() { return firmware_.Land(); }
  RequestResult Reset();
  // A request that reaches the firmware config.command_latency from now (at once with none: then
  // its result is returned); a later one's result goes to the notices of the period it acts in.
  // Requests act in the order they were submitted.
  std::optional<RequestResult> Submit(const FirmwareRequest& request);

  // One physics step; samples that fell due are appended to `out` (the camera excepted: a camera
  // instant passed in Step alone is skipped).
  void Step(PeriodOutput* out);
  // Steps up to and including the next camera instant; `out` is cleared first.
  void RunPeriod(PeriodOutput* out);
  // develop_later: makes the image of a frame RunPeriod drew, which may happen on another thread
  // while the next RunPeriod runs, and must be over before the one after that (Renderer::Develop).
  void Develop(CameraFrame* frame);

  double Now() const { return static_cast<double>(step_) * dt_; }
  int64_t StepCount() const { return step_; }
  FlightState State() const { return firmware_.State(); }
  BodyState TrueState() const { return physics_.State(); }
  Eigen::Isometry3d OpticalInWorld() const;
  uint32_t CollisionCount() const { return collisions_; }
  const Firmware& OnboardController() const { return firmware_; }
  const SimulatorConfig& Config() const { return config_; }
  const CameraModel& Camera() const { return camera_; }
  bool HasRenderer() const { return renderer_ != nullptr; }

 private:
  RequestResult Apply(const FirmwareRequest& request);
  void HandleContacts(const std::vector<ContactBegin>& begun, FlightState before, PeriodOutput* out);
  void SampleSensors(PeriodOutput* out);
  void CaptureFrame(PeriodOutput* out);

  Arena arena_;
  CameraModel camera_;
  CameraMount mount_;
  SimulatorConfig config_;
  std::unique_ptr<Renderer> renderer_;
  double dt_;
  Physics physics_;
  Firmware firmware_;
  OnboardEstimator estimator_;
  Imu imu_;
  Sonar sonar_;
  Navdata navdata_;
  RateSchedule imu_schedule_, sonar_schedule_, navdata_schedule_, gt_schedule_, camera_schedule_;
  int64_t step_ = 0;
  bool camera_due_ = false;  // the last step was a camera instant
  uint32_t collisions_ = 0;
  double battery_ = 100.0;
  Eigen::Vector3d velocity_at_last_imu_ = Eigen::Vector3d::Zero();
  double last_imu_time_ = 0.0;
  ImuSample last_imu_;
  std::vector<Eigen::Isometry3d> optical_history_;  // ring: optical pose of the last steps (motion blur)
  int exposure_steps_ = 0;
  std::vector<ContactBegin> begun_;
  std::deque<std::pair<int64_t, FirmwareRequest>> requests_;  // due step, request
};

}  // namespace imav::sim
