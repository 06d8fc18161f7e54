#include "imav_sim/sensor_profile.h"

namespace imav::sim {

bool ApplySensorProfile(const std::string& name, SimulatorConfig* config, LinkParams* link, std::string* error) {
  if (name == "ideal") {
    *link = LinkParams{};
    config->command_latency = 0.0;
    return true;
  }
  if (name != "ardrone2") {
    *error = "sensor_profile must be ideal or ardrone2, got '" + name + "'";
    return false;
  }
  // The ardrone_autonomy driver stamps every message with ros::Time::now() on reception.
  link->stamp_on_arrival = true;
  // Navdata (with the IMU and altitude the driver takes from it) arrives about 25 ms after it is
  // measured (tum_ardrone's ping of about 25 ms), with a few ms of jitter (assumed).
  link->navdata = {0.020, 0.010};
  // Video arrives about 75 ms after the attitude (tum_ardrone, from measurements; 40-500 ms seen):
  // 80-130 ms after the exposure, here, and longer only in freezes.
  link->video = {0.080, 0.050};
  // Users report choppy video: a frame in fifty lost (assumed), and now and then a short freeze
  // (about one every 200 s, 0.1-0.5 s long: assumed; longer freezes are injected as faults).
  link->frame_drop_rate = 0.02;
  link->freeze_rate = 0.005;
  link->freeze_min = 0.1;
  link->freeze_max = 0.5;
  // The video is H.264 baseline at the driver's default 4000 kbit/s for 640x360 (ardrone_autonomy's
  // launch files), through a real codec (imav_codec).
  link->h264 = true;
  link->bitrate_kbps = 4000;
  // Commands act about 100 ms after they are sent (tum_ardrone; 50-200 ms seen): 67 ms here, on
  // top of the lockstep's one camera period of command latency.
  config->command_latency = 0.067;
  // The driver republishes navdata at its loop rate, 50 Hz by default, with its IMU: each a sample
  // of the drone's 200 Hz navdata (navdata_demo off), so it carries the 200 Hz noise.
  config->navdata.rate = 50.0;
  config->imu.rate = 50.0;
  config->imu.internal_rate = 200.0;
  // The IMU: an InvenSense MPU-6050 (public teardowns of the navigation board). Its datasheet
  // (PS-MPU-6000A-00 rev. 3.4): rate noise density 0.005 deg/s/sqrt(Hz), accelerometer noise
  // density 400 ug/sqrt(Hz). Bias walks and the biases left by the drone's own start-up calibration
  // are not published: typical of the class (assumed). Each unit draws its own within +-30 %.
  ImuParams& imu = config->imu;
  imu.gyro_noise_density = 8.7e-5;
  imu.accel_noise_density = 3.9e-3;
  imu.gyro_bias_random_walk = 2.0e-5;
  imu.accel_bias_random_walk = 2.0e-3;
  imu.gyro_turn_on_bias_sigma = 0.005;
  imu.accel_turn_on_bias_sigma = 0.1;
  imu.unit_spread = 0.3;
  // Rotor vibration: the propellers turn at about 3300 rpm in hover (28,500 rpm motors, 8.75:1
  // gears), two blades: about 110 Hz at the blade pass; 0.8 m/s^2 and 0.02 rad/s on the foam-
  // mounted board (assumed; no measurement is public).
  imu.vibration_frequency = 110.0;
  imu.vibration_accel = 0.8;
  imu.vibration_gyro = 0.02;
  // The on-board velocity (optical flow of the bottom camera, fused with the IMU): its error twice
  // as large at 2 m as near the floor (assumed: a pixel of flow is more speed higher up).
  config->navdata.velocity_noise_height = 2.0;
  // The ultrasound echoes from whatever is under it: over an edge (a sill, a wall's top) from the
  // nearer surface, or not at all half of the time (assumed).
  config->sonar.solids = true;
  config->sonar.edge_dropout = 0.5;
  return true;
}

}  // namespace imav::sim
