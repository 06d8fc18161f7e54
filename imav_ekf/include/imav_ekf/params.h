// Every tunable number of the filter, with its default. The nodelet reads each one as a private
// parameter of the same name (see README.md for the list).
#pragma once

#include <array>
#include <string>

namespace imav::ekf {

// Continuous-time IMU noise: the filter's own figures for the AR.Drone 2.0, never the simulator's.
// Its navigation board carries an InvenSense MPU-6050 (public teardowns; Parrot names no part). The
// datasheet (PS-MPU-6000A-00 rev. 3.4) gives a rate noise density of 0.005 deg/s/sqrt(Hz)
// (8.7e-5 rad/s/sqrt(Hz)) and an accelerometer noise density of 400 ug/sqrt(Hz) (3.9e-3
// m/s^2/sqrt(Hz)); on a flying quadrotor rotor vibration adds to both, so the filter assumes four
// times the datasheet (an assumption: no measurement of the AR.Drone's vibration is public). The
// datasheet gives no bias random walks; these are typical of consumer MEMS parts of the class.
struct ImuNoise {
  double gyro_noise_density = 3.5e-4;        // rad/s/sqrt(Hz): 4 x 8.7e-5
  double gyro_bias_random_walk = 4.0e-5;     // rad/s^2/sqrt(Hz), assumed
  double accel_noise_density = 1.6e-2;       // m/s^2/sqrt(Hz): 4 x 3.9e-3
  double accel_bias_random_walk = 4.0e-3;    // m/s^3/sqrt(Hz), assumed
  // A unit noisier or quieter than assumed (vibration differs from airframe to airframe) is not to
  // make the filter overconfident: with `adaptive`, the white-noise variances are scaled by what the
  // IMU's own samples show. A smooth motion sampled at 200 Hz has next to no second difference, so
  // x_k - 2 x_{k-1} + x_{k-2} is noise, of variance 6 sigma^2 (sigma^2 the per-sample variance,
  // density^2 / dt): its running mean over adapt_time seconds, over density^2 / dt, is the scale,
  // kept in [min_scale, max_scale]. Innovations cannot tell (the poses' and the on-board velocity's
  // own noise hides a velocity sigma too small by 40 %); the IMU itself can.
  bool adaptive = true;
  double adapt_time = 2.0;                   // s
  double min_scale = 0.25;                   // variance scale: half to twice the densities above
  double max_scale = 4.0;
  // A spike (one sample whose rate or specific force jumps from its predecessor by more than any
  // flight can, a glitch of the sensor or its link) is not integrated: the sample takes its
  // predecessor's values and is counted. The thresholds lie above what rotors can do between two
  // samples (5-20 ms): a jump of 8 rad/s is 400 rad/s^2 or more, and one of 2.5 g in specific force
  // is an impact or a glitch. Lower ones held real steps of a hard brake (3-5 rad/s in 5 ms in the
  // simulator's manoeuvres), and the held samples' error lost the filter. spike_run samples in a
  // row that agree with each other and not with the held value are a real step (a touch-down, a
  // knock) and are taken from then on.
  double spike_gyro = 8.0;    // rad/s, on any axis, between consecutive samples
  double spike_accel = 25.0;  // m/s^2
  int spike_run = 2;
};

struct InitParams {
  double at_rest_window = 0.2;         // s of IMU before the first pose used to level the filter
  double at_rest_accel_tolerance = 0.5;  // m/s^2: | |mean f| - g | and the samples' spread (RMS per
                                         // axis; the assumed noise is 0.23 m/s^2 a sample at 200 Hz)
  double at_rest_gyro_max = 0.1;       // rad/s: every sample's rate below this
  double at_rest_velocity_max = 0.1;   // m/s: and the on-board velocity (bias removed), if any, below this
  double tilt_sigma = 0.02;            // rad, roll/pitch from the accelerometer (~ accel bias / g)
  double velocity_sigma_at_rest = 0.05;  // m/s
  double velocity_sigma_moving = 1.0;    // m/s, when (re)initialised in flight
  double gyro_bias_sigma = 0.01;       // rad/s: what the drone's own start-up gyro calibration leaves (assumed)
  double accel_bias_sigma = 0.2;       // m/s^2: the datasheet's zero-g tolerance (50 mg x, y) after the
                                       // drone's flat-trim calibration, about 40 % of it (assumed)
};

// A threshold <= 0 selects the 99 % chi-square quantile of the update's degrees of freedom.
struct PoseInput {
  bool enabled = true;
  std::array<bool, 6> mask{{true, true, true, true, true, true}};  // x y z, rotation about world X Y Z
  double position_sigma_floor = 0.02;     // m: the message's covariance is raised to at least this
  double orientation_sigma_floor = 0.005; // rad
  double time_sigma = 0.0;  // s: how well the pose's moment is known once pose_delay is taken off
  // An error the poses share from frame to frame (a camera calibration's, the mount's: it changes
  // only as the view does) does not average out over the frames as white noise would. The filter
  // carries it as a state (state.h: op, oq), a first-order Gauss-Markov offset of these stationary
  // sigmas and correlation time: successive poses still tell the motion to their white noise,
  // while the absolute pose stays known only to the offset's sigma. 0: no offset (its states stay
  // zero).
  double position_sigma_correlated = 0.0;     // m, per axis
  // A calibration's angular error moves the pose in proportion to the distance to the landmarks:
  // the position offset's stationary sigma is the larger of the one above and this times the
  // pose's range (PoseMeasurement::range), as of the latest pose.
  double position_sigma_correlated_per_m = 0.0;  // m per m of range
  double orientation_sigma_correlated = 0.0;  // rad, per axis
  double correlation_time = 1.0;              // s
  // After a gap in the images (a video freeze, lost frames), a decoder shows its artefacts, stale
  // blocks of the pictures before, until the next IDR frame: a pose from then may describe any
  // moment since the gap began. For gap_distrust_s after a gap longer than gap_s, a pose's moment is
  // taken as known only to the gap's length (the nodelet sets each PoseMeasurement's time_sigma).
  double gap_s = 0.2;
  double gap_distrust_s = 1.0;  // s: the AR.Drone's video has an IDR frame every second
  double gate = 0.0;
};

struct AltitudeInput {
  bool enabled = true;
  double sigma = 0.03;      // m
  double min_range = 0.2;   // m, the ultrasound sensor's valid range
  double max_range = 3.0;
  double max_tilt = 0.35;   // rad: beyond this the echo is unreliable and the update is skipped
  double gate = 0.0;
};

struct VelocityInput {
  bool enabled = true;
  std::array<bool, 3> mask{{true, true, true}};  // body x y z
  // The on-board velocity's accuracy is not published: 0.1 m/s white per axis, and a bias (a state
  // of the filter) drifting as a random walk of 0.01 m/s/sqrt(s), are assumed (an optical flow over
  // a floor drifts by centimetres a second); init sigma covers what it may hold at a
  // re-initialisation.
  double sigma = 0.1;               // m/s per axis, white
  double bias_random_walk = 0.01;   // m/s/sqrt(s)
  double bias_sigma = 0.05;         // m/s
  double gate = 0.0;
};

struct HealthParams {
  int lost_after_pose_rejections = 15;  // consecutive gated-out poses (0.5 s at 30 Hz) => LOST
  double lost_position_sigma = 5.0;     // m: a larger position sigma => LOST
  double time_jump_reset = 1.0;         // s: IMU time going back by more (and staying) => restart
  double max_imu_step = 0.1;            // s: a larger step between IMU samples is held (filter.h)
};

// How late each input's stamp is: a driver that stamps on arrival (the AR.Drone's does, for every
// stream) stamps each message this long after the moment it describes; the filter takes the
// message at stamp - delay. Zero for an interface that stamps at the instant described.
struct InputDelays {
  double imu = 0.0;       // s
  double pose = 0.0;      // s: the image's (the pose describes the exposure)
  double velocity = 0.0;  // s: navdata's
  double altitude = 0.0;  // s: the altimeter's
};

struct FilterParams {
  double gravity = 9.80665;     // m/s^2, standard gravity (a site's local g differs by < 0.03 m/s^2,
                                // which the accelerometer bias absorbs); world gravity is (0, 0, -g)
  double history_length = 0.6;  // s of state and IMU kept for delayed measurements (the AR.Drone's
                                // video comes 40-500 ms late)
  int max_pending = 200;        // measurements waiting for the IMU to reach their stamp
  ImuNoise imu;
  InitParams init;
  PoseInput pose;
  AltitudeInput altitude;
  VelocityInput velocity;
  HealthParams health;
  InputDelays delays;
};

// Empty when the parameters are usable, else what is wrong with them.
std::string Validate(const FilterParams& p);

// The 99 % quantile of the chi-square distribution with 1..6 degrees of freedom.
double ChiSquare99(int dof);

}  // namespace imav::ekf
