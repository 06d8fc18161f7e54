#include "imav_sim/simulator.h"

#include <cmath>
#include <sstream>

namespace imav::sim {
namespace {

constexpr uint64_t kRenderNoiseStream = 1000;  // + frame index: MixSeed streams of the image noise

Eigen::Vector3d StartPosition(const SimulatorConfig& c) {
  Eigen::Vector3d p = c.start_position;
  p.z() = std::max(p.z(), c.airframe.hull_size.z() / 2);
  return p;
}

}  // namespace

std::string ValidateConfig(const SimulatorConfig& c) {
  std::ostringstream e;
  auto positive = [&](double v, const char* name) {
    if (!(std::isfinite(v) && v > 0)) e << name << " must be positive and finite (is " << v << "); ";
  };
  positive(c.physics_rate, "physics_rate");
  positive(c.camera_rate, "camera_rate");
  positive(c.ground_truth_rate, "ground_truth_rate");
  positive(c.imu.rate, "imu_rate");
  positive(c.sonar.rate, "sonar_rate");
  positive(c.navdata.rate, "navdata_rate");
  positive(c.airframe.mass, "mass");
  positive(c.firmware.max_tilt, "max_tilt");
  positive(c.firmware.max_vertical_speed, "max_vertical_speed");
  positive(c.firmware.max_yaw_rate, "max_yaw_rate");
  positive(c.firmware.pitch_tau, "pitch_tau");
  positive(c.firmware.roll_tau, "roll_tau");
  positive(c.firmware.takeoff_altitude, "takeoff_altitude");
  for (double r : {c.camera_rate, c.ground_truth_rate, c.imu.rate, c.sonar.rate, c.navdata.rate}) {
    if (r > c.physics_rate) e << "sensor rate " << r << " Hz exceeds physics_rate " << c.physics_rate << " Hz; ";
  }
  positive(c.firmware.yaw_rate_wn, "yaw_rate_wn");
  positive(c.firmware.vz_wn, "vz_wn");
  // The reference models are integrated in closed form for under- and critical damping only.
  if (!(c.firmware.yaw_rate_zeta > 0 && c.firmware.yaw_rate_zeta <= 1)) e << "yaw_rate_zeta must be in (0, 1]; ";
  if (!(c.firmware.vz_zeta > 0 && c.firmware.vz_zeta <= 1)) e << "vz_zeta must be in (0, 1]; ";
  if (c.render.motion_blur_samples < 1) e << "motion_blur_samples must be >= 1; ";
  if (!(c.render.exposure_time >= 0 && c.render.exposure_time < 1.0 / c.camera_rate)) {
    e << "exposure_time must be >= 0 and shorter than the camera period; ";
  }
  if (c.firmware.max_tilt >= M_PI / 3) e << "max_tilt must be below 60 deg; ";
  if (!(c.sonar.min_range >= 0 && c.sonar.max_range > c.sonar.min_range)) e << "sonar range limits are inverted; ";
  if (!(c.firmware.altitude_max > c.firmware.altitude_min)) e << "altitude_max must exceed altitude_min; ";
  if (!c.start_position.allFinite() || !std::isfinite(c.start_yaw)) e << "start pose is not finite; ";
  if (std::isnan(c.camera_cut_time)) e << "camera_cut_time is NaN; ";
  for (double n : {c.imu.gyro_noise_density, c.imu.accel_noise_density, c.sonar.noise_sigma,
                   c.navdata.velocity_noise_sigma, c.render.noise_sigma}) {
    if (!(n >= 0 && std::isfinite(n))) e << "noise parameters must be >= 0 and finite; ";
  }
  return e.str();
}

void PeriodOutput::Clear() {
  imu.clear();
  navdata.clear();
  sonar.clear();
  ground_truth.clear();
  collisions.clear();
  notices.clear();
  has_frame = false;
  frame.corners.clear();
  frame.rendered = false;
  frame.undeveloped = false;
  frame.render_error.clear();
}

Simulator::Simulator(const Arena& arena, const CameraModel& camera, const CameraMount& mount,
                     const SimulatorConfig& config, std::unique_ptr<Renderer> renderer)
    : arena_(arena),
      camera_(camera),
      mount_(mount),
      config_(config),
      renderer_(std::move(renderer)),
      dt_(1.0 / config.physics_rate),
      physics_(arena_, config.airframe, dt_),
      firmware_(config.firmware, config.airframe, physics_.Inertia()),
      estimator_(config.navdata, config.seed),
      imu_(config.imu, config.seed),
      sonar_(config.sonar, config.seed, arena.solids),
      navdata_(config.navdata, config.seed),
      imu_schedule_(config.imu.rate, config.physics_rate),
      sonar_schedule_(config.sonar.rate, config.physics_rate),
      navdata_schedule_(config.navdata.rate, config.physics_rate),
      gt_schedule_(config.ground_truth_rate, config.physics_rate),
      camera_schedule_(config.camera_rate, config.physics_rate) {
  physics_.SetPose(StartPosition(config), Eigen::Quaterniond(Eigen::AngleAxisd(config.start_yaw, Eigen::Vector3d::UnitZ())));
  // Motion blur integrates over exposure_time ending at the camera instant: an even number of
  // steps, so the exposure's mid-time (the image stamp) falls on a step.
  if (config.render.motion_blur_samples > 1 && config.render.exposure_time > 0) {
    exposure_steps_ = 2 * static_cast<int>(std::lround(config.render.exposure_time / (2 * dt_)));
  }
  optical_history_.assign(exposure_steps_ + 1, OpticalInWorld());
  last_imu_.orientation = physics_.State().orientation;
}

Simulator::~Simulator() = default;

Eigen::Isometry3d Simulator::OpticalInWorld() const { return physics_.State().BaseInWorld() * mount_.BaseToOptical(); }

RequestResult Simulator::Reset() {
  bool upright = false;
  RequestResult r = firmware_.Reset(&upright);
  if (upright) {
    const BodyState s = physics_.State();
    const double yaw = RollPitchYaw(s.orientation.toRotationMatrix()).z();
    Eigen::Vector3d p = s.position;
    p.z() = config_.airframe.hull_size.z() / 2;
    physics_.SetPose(p, Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())));
    collisions_ = 0;  // a new flight
  }
  return r;
}

RequestResult Simulator::Apply(const FirmwareRequest& r) {
  switch (r.kind) {
    case FirmwareRequest::Kind::kCommand:
      SetCommand(r.command);
      return {true, ""};
    case FirmwareRequest::Kind::kTakeoff: return Takeoff();
    case FirmwareRequest::Kind::kLand: return Land();
    case FirmwareRequest::Kind::kReset: return Reset();
  }
  return {false, "unknown request"};
}

std::optional<RequestResult> Simulator::Submit(const FirmwareRequest& request) {
  if (config_.command_latency <= 0.0) return Apply(request);
  const int64_t due = step_ + std::max<int64_t>(1, std::lround(config_.command_latency / dt_));
  requests_.emplace_back(due, request);
  return std::nullopt;
}

void Simulator::Step(PeriodOutput* out) {
  while (!requests_.empty() && requests_.front().first <= step_) {
    const FirmwareRequest r = requests_.front().second;
    requests_.pop_front();
    const RequestResult res = Apply(r);
    if (r.kind != FirmwareRequest::Kind::kCommand && !res.message.empty()) {
      out->notices.push_back((res.accepted ? "" : "refused: ") + res.message);
    }
  }
  const BodyState before = physics_.State();
  const FlightState state_before = firmware_.State();
  const Wrench w = firmware_.Control(before, estimator_.VelocityBody(before), dt_);
  begun_.clear();
  physics_.Step(w.thrust, w.torque_body, &begun_);
  ++step_;
  estimator_.Advance(dt_, physics_.State().position.z());
  HandleContacts(begun_, state_before, out);
  const BodyState after = physics_.State();
  firmware_.AfterStep(after, physics_.TouchingGround());
  if (firmware_.State() != state_before) {
    out->notices.push_back(std::string("state ") + FlightStateName(state_before) + " -> " +
                           FlightStateName(firmware_.State()));
  }
  if (IsAirborne(firmware_.State())) battery_ = std::max(0.0, battery_ - config_.navdata.battery_drain * dt_);
  if (exposure_steps_ > 0) optical_history_[step_ % optical_history_.size()] = OpticalInWorld();
  SampleSensors(out);
  camera_due_ = camera_schedule_.Due(step_);
}

void Simulator::HandleContacts(const std::vector<ContactBegin>& begun, FlightState before, PeriodOutput* out) {
  if (before == FlightState::kLanded || before == FlightState::kCrashed) return;
  const FirmwareParams& p = config_.firmware;
  for (const ContactBegin& c : begun) {
    const bool ground = c.with == "ground";
    const bool crash = c.impact_speed > (ground ? p.crash_speed_ground : p.crash_speed);
    // Touching the floor is how take-off starts and landing ends; it is a collision only in flight.
    const bool normal_touch = ground && (before == FlightState::kTakingOff || before == FlightState::kLanding);
    if (normal_touch && !crash) continue;
    CollisionEvent e;
    e.stamp = Now();
    e.count = ++collisions_;
    e.with = c.with;
    e.solid = c.solid;
    e.impact_speed = c.impact_speed;
    e.crashed = crash && firmware_.State() != FlightState::kCrashed;
    if (e.crashed) {
      firmware_.Crash();
      std::ostringstream n;
      n << "crashed into " << c.with << " (" << c.solid << ") at " << c.impact_speed << " m/s";
      out->notices.push_back(n.str());
    }
    out->collisions.push_back(e);
  }
}

void Simulator::SampleSensors(PeriodOutput* out) {
  const double t = Now();
  const BodyState s = physics_.State();
  if (imu_schedule_.Due(step_)) {
    const Eigen::Vector3d accel = (s.velocity - velocity_at_last_imu_) / (t - last_imu_time_);
    last_imu_ = imu_.Sample(t, s, accel, estimator_.Attitude(s), config_.airframe.gravity,
                            firmware_.State() != FlightState::kLanded && firmware_.State() != FlightState::kCrashed);
    velocity_at_last_imu_ = s.velocity;
    last_imu_time_ = t;
    out->imu.push_back(last_imu_);
  }
  if (navdata_schedule_.Due(step_)) {
    out->navdata.push_back(navdata_.Sample(t, s, firmware_.State(), estimator_, last_imu_, battery_));
  }
  if (sonar_schedule_.Due(step_)) out->sonar.push_back(sonar_.Sample(t, s));
  if (gt_schedule_.Due(step_)) out->ground_truth.push_back({t, s});
}

void Simulator::RunPeriod(PeriodOutput* out) {
  out->Clear();
  do {
    Step(out);
  } while (!camera_due_);
  out->end = Now();
  if (out->end <= config_.camera_cut_time) CaptureFrame(out);
}

void Simulator::CaptureFrame(PeriodOutput* out) {
  const size_t n = optical_history_.size();
  const Eigen::Isometry3d end = OpticalInWorld();
  const Eigen::Isometry3d start = exposure_steps_ > 0 ? optical_history_[(step_ + 1) % n] : end;
  const Eigen::Isometry3d mid = exposure_steps_ > 0 ? optical_history_[(step_ + exposure_steps_ / 2 + 1) % n] : end;
  CameraFrame& f = out->frame;
  out->has_frame = true;
  f.index = static_cast<uint64_t>(camera_schedule_.Count());
  f.stamp = static_cast<double>(step_ - exposure_steps_ / 2) * dt_;
  f.optical_in_world = mid;
  f.corners = ProjectCorners(arena_, camera_, mid);
  if (renderer_) {
    f.noise_seed = MixSeed(config_.seed, kRenderNoiseStream + f.index);
    f.rendered = renderer_->Draw(end, start, config_.render, &f.slot, &f.render_error);
    f.undeveloped = f.rendered;
    if (!config_.develop_later) Develop(&f);
  }
}

void Simulator::Develop(CameraFrame* frame) {
  if (!frame->undeveloped) return;
  renderer_->Develop(frame->slot, config_.render, frame->noise_seed, &frame->rgb);
  frame->undeveloped = false;
}

}  // namespace imav::sim
