// The error-state EKF with a delayed-measurement history.
//
// Timeline. The filter keeps one node per IMU sample of the last history_length seconds: the
// sample and the state, covariance and update statistics after it. A measurement is stored in a
// list sorted by (stamp, kind, value). The node of sample k is computed from node k-1 alone by
// Step: propagate to each stored measurement's stamp in (t_{k-1}, t_k] (the IMU linearly
// interpolated there), update, then propagate to t_k. A measurement at or before the latest IMU
// re-runs Step from the node before its stamp to now; a newer one waits in the list until the IMU
// reaches it; one at or before the oldest node is dropped (counted). Since every node is a
// function of its predecessor and of the measurements in its interval only, the same inputs give
// bit-identical estimates whatever order they arrive in (as long as none falls out of the history).
// An exact duplicate (same stamp, kind and value) is dropped and counted; different values with
// the same stamp are all fused, in value order.
//
// Life cycle. UNINITIALISED until the first valid pose that the IMU has reached: position and yaw
// come from it; roll and pitch from the mean accelerometer over init.at_rest_window before it when
// the drone was at rest there (the IMU still, and the on-board velocity, if any, below
// init.at_rest_velocity_max: a steady flight looks still to the IMU), else from the pose too, with
// the velocity from the on-board estimate when there is one. RUNNING then. LOST when
// health.lost_after_pose_rejections consecutive poses (in stamp order) fail their gate, the
// position sigma exceeds health.lost_position_sigma, or the state turns non-finite: the history
// and stored measurements are dropped, the bias estimates kept, and the next valid pose
// re-initialises (as above; in flight the attitude then comes from the pose).
//
// IMU stamps. A sample up to health.max_imu_step after the previous one is the steady sequence. A
// duplicate, or one back by up to health.time_jump_reset, is refused. Any other stamp (far ahead,
// or far back) is held until the next sample: when that one follows the held one, the held one
// stands for a new timeline, a real gap in the IMU (propagated across) or, back by more than
// time_jump_reset, a restart of the clock (a simulator reset: everything back to UNINITIALISED);
// when it follows the steady sequence instead, the held one was a lone glitch (a message stamped
// 0.5 s ahead, say), dropped and counted in imu_glitches. So no single bad stamp moves the filter.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "imav_ekf/measurements.h"
#include "imav_ekf/params.h"
#include "imav_ekf/state.h"
#include "imav_ekf/updates.h"

namespace imav::ekf {

enum class FilterState : uint8_t { kUninitialised = 0, kRunning = 1, kLost = 2 };
enum class Input : uint8_t { kPose = 0, kAltitude = 1, kVelocity = 2 };
constexpr int kNumInputs = 3;
const char* InputName(Input input);

// What happened to one input when it was handed in.
enum class InputResult : uint8_t {
  kApplied,      // fused (or, for the IMU, predicted); see accepted for the gate's verdict
  kQueued,       // newer than the latest IMU (or waiting for initialisation): applied later
  kInitialised,  // this pose (re)initialised the filter
  kDropped,      // too old, duplicate, queue full or input disabled: see message
  kRefused,      // invalid values: see message
  kReset,        // IMU time went back: the filter restarted (the sample begins the new run)
};

struct InputReport {
  InputResult result = InputResult::kApplied;
  bool accepted = false;  // for kApplied measurements: passed the gate
  std::string message;    // why, for anything but a plain kApplied
};

// Cumulative update statistics; part of every node so that a replay recomputes them exactly.
struct UpdateStats {
  std::array<uint32_t, kNumInputs> accepted{};
  std::array<uint32_t, kNumInputs> rejected{};
  std::array<uint32_t, kNumInputs> skipped{};  // the model did not apply (sonar too tilted)
  std::array<UpdateOutcome, kNumInputs> last{};
  std::array<double, kNumInputs> last_stamp{};
  uint32_t consecutive_pose_rejections = 0;
  double offset_position_sigma = 0.0;  // the poses' position offset's stationary sigma, as of the latest pose
};

struct FilterCounters {
  UpdateStats updates;
  uint32_t dropped_too_old = 0;
  uint32_t duplicates = 0;
  uint32_t refused = 0;
  uint32_t queue_full = 0;
  uint32_t resets = 0;  // LOST transitions and time-jump restarts
  uint32_t imu_glitches = 0;  // IMU samples whose stamp left the sequence alone, dropped
  uint32_t imu_spikes = 0;    // IMU samples whose values jumped alone: their predecessor's used
};

struct Estimate {
  double t = 0.0;
  NominalState x;
  ErrorCov P = ErrorCov::Zero();
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  // body, bias-corrected, rad/s
  double gyro_noise_scale = 1.0;   // the variance scales the filter now gives the IMU's white noise
  double accel_noise_scale = 1.0;
};

// The IMU white noise's variance scales (ImuNoise::adaptive), as estimated from the samples.
struct NoiseScale {
  double gyro = 1.0, accel = 1.0;
};

class Ekf {
 public:
  // Throws std::invalid_argument when Validate(params) is not empty.
  explicit Ekf(const FilterParams& params);

  InputReport AddImu(const ImuSample& sample);
  InputReport AddPose(PoseMeasurement m);
  InputReport AddAltitude(const AltitudeMeasurement& m);
  InputReport AddVelocity(const VelocityMeasurement& m);

  FilterState state() const { return state_; }
  const std::string& state_reason() const { return state_reason_; }  // why the last change
  // The estimate at the latest IMU sample; meaningful only while state() == kRunning.
  Estimate estimate() const;
  FilterCounters counters() const;
  const FilterParams& params() const { return params_; }

 private:
  struct Node {
    ImuSample imu;
    NominalState x;
    ErrorCov P;
    UpdateStats stats;
    NoiseScale noise;  // the IMU white noise's variance scales used to reach this node (params.h)
  };
  struct Stored {
    double t;
    Input kind;
    PoseMeasurement pose;
    AltitudeMeasurement altitude;
    VelocityMeasurement velocity;
    std::vector<double> key;  // values, for a deterministic order among equal stamps
    bool accepted = false;    // the gate's verdict in the latest Step that applied it
  };

  InputReport AcceptImu(const ImuSample& sample);
  void TrackNoise(const ImuSample& sample);
  InputReport AddMeasurement(Stored m);
  Node Step(const Node& from, const ImuSample& to, const NoiseScale& noise);
  UpdateOutcome Apply(const Stored& m, NominalState& x, ErrorCov& P, const Eigen::Vector3d& omega_body) const;
  void Replay(size_t from_index);
  bool TryInitialise(std::string* message);
  void Trim();
  void CheckHealth();
  void GoLost(const std::string& why);
  void Restart(const std::string& why);
  double OldestUsableStamp() const;

  FilterParams params_;
  FilterState state_ = FilterState::kUninitialised;
  std::string state_reason_ = "waiting for the first pose";
  std::deque<Node> nodes_;             // while running: one per IMU sample of the history
  std::deque<ImuSample> imu_;          // raw IMU of the history, in every state
  std::deque<NoiseScale> imu_noise_;   // the noise scales at each sample of imu_
  std::optional<ImuSample> candidate_; // an IMU sample out of the sequence, held for the next one
  ImuSample Despike(const ImuSample& sample);  // ImuNoise::spike_*
  std::deque<ImuSample> spiked_;       // the raw samples replaced in a row (a run of them is a step)
  // The running estimate of the IMU's per-sample noise variances (TrackNoise).
  struct NoiseTracker {
    std::deque<ImuSample> last;        // the two samples before
    double gyro_var = 0.0, accel_var = 0.0;
    bool started = false;
  } tracker_;
  std::vector<Stored> measurements_;   // sorted by (t, kind, key)
  FilterCounters counters_;            // counts outside the nodes
  UpdateStats carried_stats_;          // the statistics across a LOST re-initialisation
  bool have_kept_biases_ = false;      // after LOST: the three biases and their covariance survive
  NominalState kept_biases_;
  Eigen::Matrix<double, 9, 9> kept_bias_cov_ = Eigen::Matrix<double, 9, 9>::Zero();
};

}  // namespace imav::ekf
