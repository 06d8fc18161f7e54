#include "imav_ekf/filter.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "imav_ekf/attitude_init.h"
#include "imav_ekf/propagation.h"

namespace imav::ekf {
namespace {

// The key that orders stored measurements: stamp, then kind, then values.
bool StoredLess(double ta, Input ka, const std::vector<double>& va, double tb, Input kb,
                const std::vector<double>& vb) {
  if (ta != tb) return ta < tb;
  if (ka != kb) return ka < kb;
  return va < vb;
}

std::string Seconds(double s) {
  std::ostringstream o;
  o.precision(3);
  o << std::fixed << s << " s";
  return o.str();
}

}  // namespace

const char* InputName(Input input) {
  switch (input) {
    case Input::kPose: return "pose";
    case Input::kAltitude: return "altitude";
    case Input::kVelocity: return "velocity";
  }
  return "?";
}

Ekf::Ekf(const FilterParams& params) : params_(params) {
  const std::string error = Validate(params);
  if (!error.empty()) throw std::invalid_argument("imav_ekf parameters: " + error);
}

Estimate Ekf::estimate() const {
  Estimate e;
  if (nodes_.empty()) return e;
  const Node& n = nodes_.back();
  e.t = n.imu.t;
  e.x = n.x;
  e.P = n.P;
  e.angular_velocity = n.imu.gyro - n.x.bg;
  e.gyro_noise_scale = n.noise.gyro;
  e.accel_noise_scale = n.noise.accel;
  return e;
}

FilterCounters Ekf::counters() const {
  FilterCounters c = counters_;
  c.updates = nodes_.empty() ? carried_stats_ : nodes_.back().stats;
  return c;
}

InputReport Ekf::AddImu(const ImuSample& sample) {
  const std::string bad = CheckImu(sample);
  if (!bad.empty()) {
    ++counters_.refused;
    return {InputResult::kRefused, false, bad};
  }
  if (imu_.empty()) return AcceptImu(sample);
  const double step = sample.t - imu_.back().t;
  if (step > 0.0 && step <= params_.health.max_imu_step) {
    if (candidate_) ++counters_.imu_glitches;  // the held sample was a lone glitch
    candidate_.reset();
    return AcceptImu(Despike(sample));
  }
  // A stamp out of the steady sequence. A duplicate or a small step back is refused at once. Any
  // other (far ahead, or far back) is held: the next sample decides whether it was a lone glitch
  // (refused, counted) or a new timeline (a real gap in the IMU, or a restart of the clock).
  if (step <= 0.0 && -step <= params_.health.time_jump_reset) {
    ++counters_.refused;
    return {InputResult::kRefused, false,
            "IMU stamp " + Seconds(sample.t) + " is not after the previous one (" + Seconds(imu_.back().t) +
                "): duplicate or out of order"};
  }
  if (candidate_) {
    const double after = sample.t - candidate_->t;
    if (after > 0.0 && after <= params_.health.max_imu_step) {
      const ImuSample held = *candidate_;
      candidate_.reset();
      InputReport report;
      if (held.t < imu_.back().t) {
        Restart("IMU time went back by " + Seconds(imu_.back().t - held.t) + " (simulator restart?)");
        report = {InputResult::kReset, false, state_reason_};
      }
      AcceptImu(held);
      const InputReport last = AcceptImu(sample);
      return report.result == InputResult::kReset ? report : last;
    }
    ++counters_.imu_glitches;  // the held one led nowhere
  }
  candidate_ = sample;
  return {InputResult::kDropped, false,
          "IMU stamp " + Seconds(sample.t) + " jumps " + Seconds(step) + " from the previous one: held until the " +
              "next sample shows a glitch or a new timeline"};
}

InputReport Ekf::AcceptImu(const ImuSample& sample) {
  InputReport report;
  TrackNoise(sample);
  const double dt = imu_.empty() ? 0.0 : sample.t - imu_.back().t;
  NoiseScale scale;
  if (params_.imu.adaptive && tracker_.started && dt > 0.0) {
    const auto ratio = [&](double var, double density) {
      return std::clamp(var * dt / (density * density), params_.imu.min_scale, params_.imu.max_scale);
    };
    scale.gyro = ratio(tracker_.gyro_var, params_.imu.gyro_noise_density);
    scale.accel = ratio(tracker_.accel_var, params_.imu.accel_noise_density);
  }
  imu_.push_back(sample);
  imu_noise_.push_back(scale);
  if (state_ == FilterState::kRunning) {
    nodes_.push_back(Step(nodes_.back(), sample, scale));
  } else {
    std::string message;
    if (TryInitialise(&message)) report = {InputResult::kInitialised, false, message};
  }
  Trim();
  CheckHealth();
  return report;
}

InputReport Ekf::AddPose(PoseMeasurement m) {
  if (!params_.pose.enabled) return {InputResult::kDropped, false, "pose fusion is disabled"};
  const std::string bad = CheckPose(m);
  if (!bad.empty()) {
    ++counters_.refused;
    return {InputResult::kRefused, false, bad};
  }
  Stored s{m.t, Input::kPose, m, {}, {}, {}};
  s.key.assign(m.p.data(), m.p.data() + 3);
  s.key.insert(s.key.end(), m.q.coeffs().data(), m.q.coeffs().data() + 4);
  s.key.insert(s.key.end(), m.cov.data(), m.cov.data() + 36);
  return AddMeasurement(std::move(s));
}

InputReport Ekf::AddAltitude(const AltitudeMeasurement& m) {
  if (!params_.altitude.enabled) return {InputResult::kDropped, false, "altitude fusion is disabled"};
  const std::string bad = CheckAltitude(m, params_.altitude);
  if (!bad.empty()) {
    ++counters_.refused;
    return {InputResult::kRefused, false, bad};
  }
  Stored s{m.t, Input::kAltitude, {}, m, {}, {m.range}};
  return AddMeasurement(std::move(s));
}

InputReport Ekf::AddVelocity(const VelocityMeasurement& m) {
  if (!params_.velocity.enabled) return {InputResult::kDropped, false, "velocity fusion is disabled"};
  const std::string bad = CheckVelocity(m);
  if (!bad.empty()) {
    ++counters_.refused;
    return {InputResult::kRefused, false, bad};
  }
  Stored s{m.t, Input::kVelocity, {}, {}, m, {m.v_body.x(), m.v_body.y(), m.v_body.z()}};
  return AddMeasurement(std::move(s));
}

double Ekf::OldestUsableStamp() const {
  if (state_ == FilterState::kRunning) return nodes_.front().imu.t;
  return imu_.empty() ? -std::numeric_limits<double>::infinity() : imu_.front().t;
}

InputReport Ekf::AddMeasurement(Stored m) {
  const char* name = InputName(m.kind);
  const double oldest = OldestUsableStamp();
  if (m.t <= oldest) {
    ++counters_.dropped_too_old;
    return {InputResult::kDropped, false,
            std::string(name) + " at " + Seconds(m.t) + " is older than the history (oldest " + Seconds(oldest) +
                ", history_length " + Seconds(params_.history_length) + ")"};
  }
  const auto pos = std::lower_bound(measurements_.begin(), measurements_.end(), m, [](const Stored& a, const Stored& b) {
    return StoredLess(a.t, a.kind, a.key, b.t, b.kind, b.key);
  });
  if (pos != measurements_.end() && pos->t == m.t && pos->kind == m.kind && pos->key == m.key) {
    ++counters_.duplicates;
    return {InputResult::kDropped, false, std::string(name) + " at " + Seconds(m.t) + " is a duplicate"};
  }
  const double latest_imu = imu_.empty() ? -std::numeric_limits<double>::infinity() : imu_.back().t;
  const bool waits = state_ != FilterState::kRunning || m.t > latest_imu;
  if (waits) {
    const auto pending = std::count_if(measurements_.begin(), measurements_.end(),
                                       [latest_imu](const Stored& s) { return s.t > latest_imu; });
    if (pending >= params_.max_pending) {
      ++counters_.queue_full;
      return {InputResult::kDropped, false,
              std::string(name) + " at " + Seconds(m.t) + " dropped: " + std::to_string(pending) +
                  " measurements already wait for the IMU (max_pending)"};
    }
  }
  const double t = m.t;
  const size_t index = static_cast<size_t>(pos - measurements_.begin());
  measurements_.insert(pos, std::move(m));

  if (state_ != FilterState::kRunning) {
    std::string message;
    if (TryInitialise(&message)) {
      Trim();
      CheckHealth();
      return {InputResult::kInitialised, true, message};
    }
    return {InputResult::kQueued, false, std::string(name) + " waits: " + state_reason_};
  }
  if (t > latest_imu) return {InputResult::kQueued, false, {}};

  // Re-run from the last node before the stamp to now.
  const auto after = std::lower_bound(nodes_.begin(), nodes_.end(), t,
                                      [](const Node& n, double stamp) { return n.imu.t < stamp; });
  Replay(static_cast<size_t>(after - nodes_.begin()) - 1);
  InputReport report{InputResult::kApplied, measurements_[index].accepted, {}};
  CheckHealth();
  return report;
}

// The second difference of the samples (noise: see ImuNoise::adaptive), a running mean over
// adapt_time seconds, per axis.
ImuSample Ekf::Despike(const ImuSample& sample) {
  const ImuNoise& n = params_.imu;
  const ImuSample& last = imu_.back();
  const auto jumps = [&](const ImuSample& a, const ImuSample& b) {
    return (a.gyro - b.gyro).cwiseAbs().maxCoeff() > n.spike_gyro ||
           (a.accel - b.accel).cwiseAbs().maxCoeff() > n.spike_accel;
  };
  if (!jumps(sample, last)) {
    spiked_.clear();
    return sample;
  }
  // Replaced samples in a row that agree among themselves: the signal has stepped, take it.
  if (!spiked_.empty() && !jumps(sample, spiked_.back())) {
    spiked_.push_back(sample);
    if (static_cast<int>(spiked_.size()) >= n.spike_run) {
      spiked_.clear();
      return sample;
    }
  } else {
    spiked_.assign(1, sample);
  }
  ++counters_.imu_spikes;
  ImuSample held = last;
  held.t = sample.t;
  return held;
}

void Ekf::TrackNoise(const ImuSample& sample) {
  NoiseTracker& k = tracker_;
  if (k.last.size() == 2) {
    const double dt = sample.t - k.last.back().t;
    const Eigen::Vector3d dg = sample.gyro - 2.0 * k.last[1].gyro + k.last[0].gyro;
    const Eigen::Vector3d da = sample.accel - 2.0 * k.last[1].accel + k.last[0].accel;
    const double g = dg.squaredNorm() / 18.0, a = da.squaredNorm() / 18.0;  // 3 axes, 6 sigma^2 each
    if (!k.started) {
      k.gyro_var = g;
      k.accel_var = a;
      k.started = true;
    } else {
      const double alpha = std::min(1.0, dt / params_.imu.adapt_time);
      k.gyro_var += alpha * (g - k.gyro_var);
      k.accel_var += alpha * (a - k.accel_var);
    }
    k.last.pop_front();
  }
  k.last.push_back(sample);
}

Ekf::Node Ekf::Step(const Node& from, const ImuSample& to, const NoiseScale& scale) {
  Node n{to, from.x, from.P, from.stats, scale};
  ImuNoise noise = params_.imu;
  noise.gyro_noise_density *= std::sqrt(scale.gyro);
  noise.accel_noise_density *= std::sqrt(scale.accel);
  PoseOffsetModel offset{n.stats.offset_position_sigma, params_.pose.orientation_sigma_correlated,
                         params_.pose.correlation_time};
  ImuSample at = from.imu;
  auto it = std::upper_bound(measurements_.begin(), measurements_.end(), from.imu.t,
                             [](double stamp, const Stored& s) { return stamp < s.t; });
  for (; it != measurements_.end() && it->t <= to.t; ++it) {
    const ImuSample there = Interpolate(from.imu, to, it->t);
    Propagate(n.x, n.P, at, there, noise, params_.velocity.bias_random_walk, params_.gravity, offset);
    at = there;
    const UpdateOutcome out = Apply(*it, n.x, n.P, there.gyro - n.x.bg);
    const int k = static_cast<int>(it->kind);
    it->accepted = out.accepted;
    if (!out.used) {
      ++n.stats.skipped[k];
      continue;
    }
    n.stats.last[k] = out;
    n.stats.last_stamp[k] = it->t;
    if (out.accepted) {
      ++n.stats.accepted[k];
    } else {
      ++n.stats.rejected[k];
    }
    if (it->kind == Input::kPose) {
      n.stats.consecutive_pose_rejections = out.accepted ? 0 : n.stats.consecutive_pose_rejections + 1;
      offset.position_sigma = n.stats.offset_position_sigma = OffsetPositionSigma(it->pose, params_.pose);
    }
  }
  Propagate(n.x, n.P, at, to, noise, params_.velocity.bias_random_walk, params_.gravity, offset);
  return n;
}

UpdateOutcome Ekf::Apply(const Stored& m, NominalState& x, ErrorCov& P, const Eigen::Vector3d& omega_body) const {
  switch (m.kind) {
    case Input::kPose: return UpdatePose(x, P, m.pose, params_.pose, omega_body);
    case Input::kAltitude: return UpdateAltitude(x, P, m.altitude, params_.altitude);
    case Input::kVelocity: return UpdateVelocity(x, P, m.velocity, params_.velocity);
  }
  return {};
}

void Ekf::Replay(size_t from_index) {
  for (size_t k = from_index + 1; k < nodes_.size(); ++k) nodes_[k] = Step(nodes_[k - 1], nodes_[k].imu, nodes_[k].noise);
}

bool Ekf::TryInitialise(std::string* message) {
  if (imu_.empty()) return false;
  // The earliest stored pose that the IMU has reached (older ones were trimmed away).
  const auto pose = std::find_if(measurements_.begin(), measurements_.end(), [this](const Stored& s) {
    return s.kind == Input::kPose && s.t >= imu_.front().t && s.t <= imu_.back().t;
  });
  if (pose == measurements_.end()) return false;
  const PoseMeasurement m = pose->pose;
  // The last IMU sample at or before the pose: the pose is taken as the state there (less than one
  // IMU period earlier; its covariance covers that motion at flight speeds).
  size_t j = 0;
  while (j + 1 < imu_.size() && imu_[j + 1].t <= m.t) ++j;

  Node n;
  n.imu = imu_[j];
  n.noise = imu_noise_[j];
  n.x.p = m.p;
  n.P.setZero();
  const Matrix6d R = PoseNoise(m, params_.pose);
  // The pose is p + op with the offset op unknown (its prior: zero, of its stationary sigma): p
  // carries the pose's noise and the offset's, and is anti-correlated with op. Likewise for the
  // attitude and oq below.
  const double op_sigma = OffsetPositionSigma(m, params_.pose);
  const double op2 = op_sigma * op_sigma;
  const double oq2 = params_.pose.orientation_sigma_correlated * params_.pose.orientation_sigma_correlated;
  n.P.block<3, 3>(kP, kP) = R.block<3, 3>(0, 0) + op2 * Eigen::Matrix3d::Identity();
  n.P.block<3, 3>(kOp, kOp) = op2 * Eigen::Matrix3d::Identity();
  n.P.block<3, 3>(kP, kOp) = -op2 * Eigen::Matrix3d::Identity();
  n.P.block<3, 3>(kOp, kP) = -op2 * Eigen::Matrix3d::Identity();
  n.P.block<3, 3>(kOq, kOq) = oq2 * Eigen::Matrix3d::Identity();
  if (have_kept_biases_) {
    n.x.bg = kept_biases_.bg;
    n.x.ba = kept_biases_.ba;
    n.x.bv = kept_biases_.bv;
    n.P.block<9, 9>(kBg, kBg) = kept_bias_cov_;
  } else {
    n.P.block<3, 3>(kBg, kBg).diagonal().setConstant(params_.init.gyro_bias_sigma * params_.init.gyro_bias_sigma);
    n.P.block<3, 3>(kBa, kBa).diagonal().setConstant(params_.init.accel_bias_sigma * params_.init.accel_bias_sigma);
    n.P.block<3, 3>(kBv, kBv).diagonal().setConstant(params_.velocity.bias_sigma * params_.velocity.bias_sigma);
  }
  Eigen::Vector3d f;
  // The on-board velocity at the pose: the newest at or before it within the at-rest window. A
  // drone flying at a steady speed looks at rest to the IMU alone; to the on-board velocity it does
  // not (a re-initialisation in flight, after the filter was lost).
  const Stored* on_board = nullptr;
  const bool all_axes = std::all_of(params_.velocity.mask.begin(), params_.velocity.mask.end(), [](bool b) { return b; });
  for (const Stored& s : measurements_) {
    if (all_axes && s.kind == Input::kVelocity && s.t <= m.t && s.t >= m.t - params_.init.at_rest_window) on_board = &s;
  }
  const Eigen::Vector3d v_body = on_board ? Eigen::Vector3d(on_board->velocity.v_body - n.x.bv) : Eigen::Vector3d::Zero();
  const bool at_rest = MeanForceAtRest(imu_, n.imu.t, params_.init, params_.gravity, &f) &&
                       v_body.norm() <= params_.init.at_rest_velocity_max;
  double v_sigma = params_.init.velocity_sigma_moving;
  std::string how;
  if (at_rest) {
    n.x.q = LevelledAttitude(f - n.x.ba, YawOf(m.q));
    const double tilt2 = params_.init.tilt_sigma * params_.init.tilt_sigma;
    n.P.block<3, 3>(kTh, kTh).diagonal() << tilt2, tilt2, R(5, 5) + oq2;  // body ~ world axes when level
    // Yaw from the pose: true = Exp(-oq) q_m, so dtheta_z ~ -oq_z (body z ~ world z when level).
    n.P(kTh + 2, kOq + 2) = n.P(kOq + 2, kTh + 2) = -oq2;
    v_sigma = params_.init.velocity_sigma_at_rest;
    how = "roll/pitch from the accelerometer at rest, position and yaw from the pose";
  } else {
    n.x.q = m.q;
    const Eigen::Matrix3d Rt = m.q.toRotationMatrix().transpose();
    // world axes -> body axes; the true attitude Exp(-oq) q_m = q_m Exp(-R^T oq): dtheta ~ -R^T oq.
    n.P.block<3, 3>(kTh, kTh) = Rt * (R.block<3, 3>(3, 3) + oq2 * Eigen::Matrix3d::Identity()) * Rt.transpose();
    n.P.block<3, 3>(kTh, kOq) = -oq2 * Rt;
    n.P.block<3, 3>(kOq, kTh) = -oq2 * Rt.transpose();
    how = "position and attitude from the pose (not at rest)";
    if (on_board) {
      // v_measured = R^T v + bias + noise: the velocity from it, as uncertain as noise and bias.
      n.x.v = m.q * v_body;
      v_sigma = std::hypot(params_.velocity.sigma, params_.velocity.bias_sigma);
      how += ", velocity from the on-board estimate";
    }
  }
  n.P.block<3, 3>(kV, kV).diagonal().setConstant(v_sigma * v_sigma);
  n.stats = carried_stats_;
  n.stats.consecutive_pose_rejections = 0;
  n.stats.offset_position_sigma = op_sigma;
  ++n.stats.accepted[static_cast<int>(Input::kPose)];
  n.stats.last_stamp[static_cast<int>(Input::kPose)] = m.t;

  measurements_.erase(pose);
  nodes_.assign(1, n);
  for (size_t k = j + 1; k < imu_.size(); ++k) nodes_.push_back(Step(nodes_.back(), imu_[k], imu_noise_[k]));
  const bool again = state_ == FilterState::kLost;
  state_ = FilterState::kRunning;
  state_reason_ = (again ? "re-initialised at " : "initialised at ") + Seconds(m.t) + ": " + how;
  *message = state_reason_;
  return true;
}

void Ekf::Trim() {
  if (!imu_.empty()) {
    const double keep = std::max(params_.history_length, params_.init.at_rest_window);
    while (imu_.size() > 2 && imu_[1].t <= imu_.back().t - keep) {
      imu_.pop_front();
      imu_noise_.pop_front();
    }
  }
  if (state_ == FilterState::kRunning) {
    while (nodes_.size() > 1 && nodes_[1].imu.t <= nodes_.back().imu.t - params_.history_length) nodes_.pop_front();
  }
  const double oldest = OldestUsableStamp();
  const auto keep_from = std::upper_bound(measurements_.begin(), measurements_.end(), oldest,
                                          [](double stamp, const Stored& s) { return stamp < s.t; });
  measurements_.erase(measurements_.begin(), keep_from);
}

void Ekf::CheckHealth() {
  if (state_ != FilterState::kRunning) return;
  const Node& n = nodes_.back();
  if (!IsFinite(n.x) || !n.P.allFinite()) {
    GoLost("the state became non-finite");
    return;
  }
  const int limit = params_.health.lost_after_pose_rejections;
  if (n.stats.consecutive_pose_rejections >= static_cast<uint32_t>(limit)) {
    GoLost(std::to_string(n.stats.consecutive_pose_rejections) + " consecutive poses failed the gate");
    return;
  }
  const double sigma = PositionSigmaMax(n.P);
  if (sigma > params_.health.lost_position_sigma) {
    std::ostringstream o;
    o << "position sigma " << sigma << " m exceeds lost_position_sigma " << params_.health.lost_position_sigma << " m";
    GoLost(o.str());
  }
}

void Ekf::GoLost(const std::string& why) {
  const Node& n = nodes_.back();
  have_kept_biases_ = IsFinite(n.x) && n.P.block<9, 9>(kBg, kBg).allFinite();
  if (have_kept_biases_) {
    kept_biases_ = n.x;
    kept_bias_cov_ = n.P.block<9, 9>(kBg, kBg);
  }
  carried_stats_ = n.stats;
  carried_stats_.consecutive_pose_rejections = 0;
  nodes_.clear();
  measurements_.clear();  // the poses that lost it must not re-initialise it
  ++counters_.resets;
  state_ = FilterState::kLost;
  state_reason_ = "lost: " + why + "; waiting for the next valid pose";
}

void Ekf::Restart(const std::string& why) {
  const uint32_t resets = counters_.resets + 1;
  candidate_.reset();
  spiked_.clear();
  nodes_.clear();
  imu_.clear();
  imu_noise_.clear();
  tracker_ = NoiseTracker{};
  measurements_.clear();
  counters_ = FilterCounters{};
  counters_.resets = resets;
  carried_stats_ = UpdateStats{};
  have_kept_biases_ = false;
  state_ = FilterState::kUninitialised;
  state_reason_ = "restarted: " + why + "; waiting for the first pose";
}

}  // namespace imav::ekf
