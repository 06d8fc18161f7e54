#include "simulator_params.h"

#include <cmath>
#include <sstream>

#include "imav_common/config_paths.h"
#include "imav_sim/sensor_profile.h"

namespace imav::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

class Reader {
 public:
  Reader(const ros::NodeHandle& pnh, std::ostringstream* log, std::ostringstream* error)
      : pnh_(pnh), log_(log), error_(error) {}
  template <typename T>
  void Get(const std::string& name, T* value) {
    const bool given = pnh_.getParam(name, *value);
    if (!given && pnh_.hasParam(name)) *error_ << name << " has the wrong type; ";
    *log_ << "  " << name << " = " << *value << (given ? "" : " (default)") << "\n";
  }
  void Deg(const std::string& name, double* radians) {
    double deg = *radians / kDeg;
    Get(name, &deg);
    *radians = deg * kDeg;
  }
  void Vector3(const std::string& name, Eigen::Vector3d* v) {
    std::ostringstream* error = error_;
    std::vector<double> xs;
    if (!pnh_.hasParam(name)) {
      *log_ << "  " << name << " = [" << v->transpose() << "] (default)\n";
      return;
    }
    if (!pnh_.getParam(name, xs)) {
      *error << name << " must be a list of 3 numbers; ";
      return;
    }
    if (xs.size() != 3) {
      *error << name << " must be a list of 3 numbers (has " << xs.size() << "); ";
      return;
    }
    *v = Eigen::Vector3d(xs[0], xs[1], xs[2]);
    *log_ << "  " << name << " = [" << v->transpose() << "]\n";
  }

 private:
  const ros::NodeHandle& pnh_;
  std::ostringstream* log_;
  std::ostringstream* error_;
};

}  // namespace

bool ReadSettings(const ros::NodeHandle& pnh, NodeletSettings* s, std::string* log, std::string* error) {
  std::ostringstream l, e;
  Reader r(pnh, &l, &e);
  s->arena_file = DefaultArenaPath();
  s->camera_info_file = DefaultCameraInfoPath();
  s->camera_mount_file = DefaultCameraMountPath();
  r.Get("arena_file", &s->arena_file);
  r.Get("camera_info_file", &s->camera_info_file);
  r.Get("camera_mount_file", &s->camera_mount_file);

  SimulatorConfig& c = s->config;
  // The profile first: it gives the defaults of what follows.
  r.Get("sensor_profile", &s->sensor_profile);
  std::string profile_error;
  if (!ApplySensorProfile(s->sensor_profile, &c, &s->link, &profile_error)) e << profile_error << "; ";
  int seed = static_cast<int>(c.seed);
  r.Get("seed", &seed);
  if (seed < 0) e << "seed must be >= 0 (is " << seed << "); ";
  c.seed = static_cast<uint64_t>(seed);
  r.Get("start_x", &c.start_position.x());
  r.Get("start_y", &c.start_position.y());
  r.Get("start_z", &c.start_position.z());
  r.Deg("start_yaw_deg", &c.start_yaw);

  r.Get("lockstep", &s->lockstep);
  r.Get("real_time_factor", &s->real_time_factor);
  r.Get("lockstep_timeout_s", &s->lockstep_timeout_s);
  r.Get("command_latency_frames", &s->command_latency_frames);
  r.Get("tick_subscribers", &s->tick_subscribers);
  r.Get("startup_timeout_s", &s->startup_timeout_s);
  if (s->tick_subscribers < 1) e << "tick_subscribers must be >= 1; ";
  if (s->command_latency_frames != 0 && s->command_latency_frames != 1) {
    e << "command_latency_frames must be 0 or 1 (is " << s->command_latency_frames << "); ";
  }
  if (!(s->startup_timeout_s > 0 && std::isfinite(s->startup_timeout_s))) e << "startup_timeout_s must be > 0; ";
  if (!(s->real_time_factor >= 0 && std::isfinite(s->real_time_factor))) e << "real_time_factor must be >= 0; ";
  if (!(s->lockstep_timeout_s > 0 && std::isfinite(s->lockstep_timeout_s))) e << "lockstep_timeout_s must be > 0; ";
  double cut = -1.0;
  r.Get("camera_cut_time", &cut);  // < 0: never
  c.camera_cut_time = cut < 0 ? std::numeric_limits<double>::infinity() : cut;

  r.Get("physics_rate", &c.physics_rate);
  r.Get("camera_rate", &c.camera_rate);
  r.Get("imu_rate", &c.imu.rate);
  r.Get("navdata_rate", &c.navdata.rate);
  r.Get("sonar_rate", &c.sonar.rate);
  r.Get("ground_truth_rate", &c.ground_truth_rate);

  r.Get("imu_gyro_noise_density", &c.imu.gyro_noise_density);
  r.Get("imu_gyro_bias_random_walk", &c.imu.gyro_bias_random_walk);
  r.Get("imu_gyro_turn_on_bias_sigma", &c.imu.gyro_turn_on_bias_sigma);
  r.Get("imu_accel_noise_density", &c.imu.accel_noise_density);
  r.Get("imu_accel_bias_random_walk", &c.imu.accel_bias_random_walk);
  r.Get("imu_accel_turn_on_bias_sigma", &c.imu.accel_turn_on_bias_sigma);
  r.Get("imu_internal_rate", &c.imu.internal_rate);
  r.Get("imu_unit_spread", &c.imu.unit_spread);
  r.Get("imu_vibration_gyro", &c.imu.vibration_gyro);
  r.Get("imu_vibration_accel", &c.imu.vibration_accel);
  r.Get("imu_vibration_frequency", &c.imu.vibration_frequency);
  if (!(c.imu.unit_spread >= 0 && c.imu.unit_spread < 1)) e << "imu_unit_spread must be in [0, 1); ";
  if (!(c.imu.internal_rate >= 0)) e << "imu_internal_rate must be >= 0; ";
  if (!(c.imu.vibration_gyro >= 0 && c.imu.vibration_accel >= 0 && c.imu.vibration_frequency > 0)) {
    e << "imu vibration amplitudes must be >= 0 and its frequency > 0; ";
  }
  r.Get("sonar_noise_sigma", &c.sonar.noise_sigma);
  r.Get("sonar_min_range", &c.sonar.min_range);
  r.Get("sonar_max_range", &c.sonar.max_range);
  r.Get("sonar_solids", &c.sonar.solids);
  r.Get("sonar_edge_dropout", &c.sonar.edge_dropout);
  if (!(c.sonar.edge_dropout >= 0 && c.sonar.edge_dropout <= 1)) e << "sonar_edge_dropout must be in [0, 1]; ";
  r.Get("navdata_velocity_noise_sigma", &c.navdata.velocity_noise_sigma);
  r.Get("navdata_velocity_bias_random_walk", &c.navdata.velocity_bias_random_walk);
  r.Deg("navdata_attitude_noise_sigma_deg", &c.navdata.attitude_noise_sigma);
  r.Deg("navdata_yaw_drift_random_walk_deg", &c.navdata.yaw_drift_random_walk);
  r.Get("navdata_altitude_noise_sigma", &c.navdata.altitude_noise_sigma);
  r.Get("navdata_velocity_noise_height", &c.navdata.velocity_noise_height);
  if (!(c.navdata.velocity_noise_height >= 0)) e << "navdata_velocity_noise_height must be >= 0; ";

  FirmwareParams& f = c.firmware;
  r.Deg("max_tilt_deg", &f.max_tilt);
  r.Get("max_vertical_speed", &f.max_vertical_speed);
  r.Deg("max_yaw_rate_deg", &f.max_yaw_rate);
  r.Get("altitude_min", &f.altitude_min);
  r.Get("altitude_max", &f.altitude_max);
  r.Get("takeoff_altitude", &f.takeoff_altitude);
  r.Get("pitch_tau", &f.pitch_tau);
  r.Get("roll_tau", &f.roll_tau);
  r.Get("yaw_rate_wn", &f.yaw_rate_wn);
  r.Get("yaw_rate_zeta", &f.yaw_rate_zeta);
  r.Get("vz_wn", &f.vz_wn);
  r.Get("vz_zeta", &f.vz_zeta);
  r.Get("crash_speed", &f.crash_speed);
  r.Get("crash_speed_ground", &f.crash_speed_ground);
  r.Get("mass", &c.airframe.mass);
  r.Get("command_latency", &c.command_latency);
  if (!(c.command_latency >= 0 && c.command_latency < 1.0)) e << "command_latency must be in [0, 1) s; ";

  // The link and the driver (sensor_link.h).
  LinkParams& k = s->link;
  r.Get("stamp_on_arrival", &k.stamp_on_arrival);
  r.Get("navdata_latency", &k.navdata.base);
  r.Get("navdata_latency_jitter", &k.navdata.jitter);
  r.Get("video_latency", &k.video.base);
  r.Get("video_latency_jitter", &k.video.jitter);
  r.Get("frame_drop_rate", &k.frame_drop_rate);
  r.Get("freeze_rate", &k.freeze_rate);
  r.Get("freeze_min", &k.freeze_min);
  r.Get("freeze_max", &k.freeze_max);
  r.Get("h264", &k.h264);
  r.Get("h264_bitrate_kbps", &k.bitrate_kbps);
  r.Get("h264_keyframe_interval", &k.keyframe_interval);
  FaultParams& q = s->faults;
  r.Get("fault_imu_spike_rate", &q.imu_spike_rate);
  r.Get("fault_imu_spike_gyro", &q.imu_spike_gyro);
  r.Get("fault_imu_spike_accel", &q.imu_spike_accel);
  r.Get("fault_imu_stamp_glitch_at", &q.imu_stamp_glitch_at);
  r.Get("fault_imu_stamp_glitch", &q.imu_stamp_glitch);
  r.Get("fault_camera_freeze_at", &q.camera_freeze_at);
  r.Get("fault_camera_freeze_s", &q.camera_freeze_s);
  r.Get("fault_corrupt_images_at", &q.corrupt_images_at);
  r.Get("fault_corrupt_images", &q.corrupt_images);
  r.Get("fault_navdata_dropout_at", &q.navdata_dropout_at);
  r.Get("fault_navdata_dropout_s", &q.navdata_dropout_s);
  e << ValidateLink(k, q);

  RenderSettings& g = c.render;
  r.Get("render", &s->render);
  r.Get("ambient", &g.ambient);
  r.Get("sun", &g.sun);
  r.Vector3("sun_direction", &g.sun_direction);
  r.Get("exposure", &g.exposure);
  r.Get("image_noise_sigma", &g.noise_sigma);
  r.Get("motion_blur_samples", &g.motion_blur_samples);
  r.Get("exposure_time", &g.exposure_time);
  r.Get("distractors", &s->distractors);
  // The camera as it really is (camera_effects.h, imav_sim/render/shutter_remap.h).
  r.Get("image_motion_blur", &g.image_motion_blur);
  r.Get("image_motion_blur_max_taps", &g.image_motion_blur_max_taps);
  r.Get("rolling_shutter_readout", &g.rolling_shutter_readout);
  r.Get("vignetting", &g.vignetting);
  AutoExposureParams& a = c.auto_exposure;
  r.Get("auto_exposure", &a.enabled);
  r.Get("auto_exposure_target", &a.target);
  r.Get("auto_exposure_time_constant", &a.time_constant);
  r.Get("auto_exposure_min_gain", &a.min_gain);
  r.Get("auto_exposure_max_gain", &a.max_gain);
  LensParams& lens = c.lens;
  std::string lens_name = LensKindName(lens.kind);
  r.Get("lens", &lens_name);
  if (!ParseLensKind(lens_name, &lens.kind)) e << "lens must be nominal, drawn or driver_published, got '" << lens_name << "'; ";
  r.Get("lens_focal_error", &lens.focal_error);
  r.Get("lens_centre_error", &lens.centre_error);
  r.Get("lens_k1_error", &lens.k1_error);
  r.Deg("lens_mount_error_deg", &lens.mount_error);

  e << ValidateConfig(c);
  *log = l.str();
  *error = e.str();
  return error->empty();
}

}  // namespace imav::sim
