// The AR.Drone's WiFi link and its ground driver, between the simulated drone and the stack.
//
// With `h264`, every frame is encoded on the drone's side (imav_codec: libx264, baseline, at
// `bitrate_kbps`), the packets cross the link (a lost frame is a lost packet) and are decoded on
// arrival, in order: after a loss the picture shows the decoder's artefacts until the next IDR
// frame ("Decoding failed for a P frame ..."), and a packet that yields no picture gives no image.
//
// The simulator's sensors sample at the moment they describe (PeriodOutput, true times). The link
// delivers each stream late by its latency (a base plus a uniform jitter), in order within the
// stream, and, when the driver does (`stamp_on_arrival`, as ardrone_autonomy does: ros::Time::now()
// on reception), stamps each message with its arrival instead of its moment. Video frames may be
// lost (`frame_drop_rate`, per frame) or frozen (random freezes of freeze_min..freeze_max seconds,
// `freeze_rate` of them per second). Faults injected by parameter (FaultParams) act here too. With
// every latency zero and nothing lost, a period's samples come out in the same period, unchanged.
// Seeded: one random stream per stream of data, so a seed fixes every delay and loss.
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "imav_sim/simulator.h"

namespace imav::codec {
class H264Encoder;
class H264Decoder;
}  // namespace imav::codec

namespace imav::sim {

struct StreamLatency {
  double base = 0.0;    // s
  double jitter = 0.0;  // s: uniform in [0, jitter] on top of the base
};

struct LinkParams {
  bool stamp_on_arrival = false;
  StreamLatency navdata;  // navdata, and the IMU and altitude the driver takes from it
  StreamLatency video;
  double frame_drop_rate = 0.0;  // probability that a frame is lost on the way
  double freeze_rate = 0.0;      // random video freezes per second
  double freeze_min = 0.1, freeze_max = 2.0;  // s, the length of a random freeze
  bool h264 = false;             // every frame through the H.264 codec (imav_codec)
  int bitrate_kbps = 4000;       // the ardrone_autonomy driver's default
  int keyframe_interval = 30;    // frames between IDR frames (imav_codec's choice, see h264.h)
};

// Injected faults; a time < 0 means never. Times are the moments the data describe (sim time).
struct FaultParams {
  double imu_spike_rate = 0.0;       // spikes per second on the IMU
  double imu_spike_gyro = 4.0;       // rad/s added to one axis of a spiked sample
  double imu_spike_accel = 30.0;     // m/s^2 added to one axis
  double imu_stamp_glitch_at = -1.0; // the first IMU message from then on is stamped...
  double imu_stamp_glitch = 0.5;     // ... this much late (ahead of its neighbours)
  double camera_freeze_at = -1.0;    // no frame from then on...
  double camera_freeze_s = 0.0;      // ... for this long
  double corrupt_images_at = -1.0;   // from then on...
  int corrupt_images = 0;            // ... this many images come malformed (size, encoding, data)
  double navdata_dropout_at = -1.0;  // no navdata (nor IMU, nor altitude) from then on...
  double navdata_dropout_s = 0.0;    // ... for this long
};

// How a delivered image is malformed (the corrupt_images fault).
enum class Corruption { kNone, kWrongSize, kWrongEncoding, kTruncated };

template <typename T>
struct Arrived {
  double arrival;  // when it reaches the driver
  double stamp;    // as the driver stamps it
  T sample;
};

struct DeliveredFrame {
  double arrival;
  double stamp;
  CameraFrame frame;
  Corruption corruption = Corruption::kNone;
  std::vector<uint8_t> packet;  // h264: the encoded frame on its way (frame.rgb empty until decoded)
  int64_t packet_index = -1;    // h264: the frame's index in the stream
  bool decoded_with_errors = false;
};

// What reaches the stack in one period, in arrival order within each stream.
struct Delivery {
  std::vector<Arrived<ImuSample>> imu;
  std::vector<Arrived<NavdataSample>> navdata;
  std::vector<Arrived<SonarSample>> sonar;
  std::vector<DeliveredFrame> frames;
  std::vector<std::string> notices;  // freezes, drops and faults, in words
  void Clear();
};

// Empty when usable, else what is wrong (names the field).
std::string ValidateLink(const LinkParams& link, const FaultParams& faults);

class SensorLink {
 public:
  // Images are width x height rgb8 (the camera's size).
  SensorLink(const LinkParams& link, const FaultParams& faults, uint64_t seed, int width = 640, int height = 360);
  ~SensorLink();

  // Hands over a period's samples (the frame's image already made); the frame is moved from.
  void Push(PeriodOutput* period);
  // What has arrived by `until` (s), oldest first; `out` is cleared first.
  void Deliver(double until, Delivery* out);

  // True when everything ever pushed arrives at once and unchanged (no latency, loss or fault).
  bool Transparent() const;
  uint64_t Spikes() const { return spikes_; }  // IMU samples the spike fault changed so far
  uint64_t DamagedFrames() const { return damaged_; }  // h264: frames decoded with errors so far
  uint64_t UndecodedFrames() const { return undecoded_; }  // h264: packets that gave no picture

 private:
  double Arrival(double t, const StreamLatency& latency, std::mt19937_64& rng, double* last);
  bool NavdataDropped(double t) const;
  void NavdataPackets(const PeriodOutput& period);
  double NavdataArrival(double t) const;

  LinkParams link_;
  FaultParams faults_;
  int width_, height_;
  std::mt19937_64 navdata_rng_, video_rng_, fault_rng_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  double last_navdata_arrival_ = -1.0, last_video_arrival_ = -1.0;
  std::vector<std::pair<double, double>> packets_;  // this period's navdata packets: moment, arrival
  double freeze_until_ = -1.0;
  double last_frame_t_ = 0.0, last_imu_t_ = 0.0;
  uint64_t spikes_ = 0, damaged_ = 0, undecoded_ = 0;
  std::unique_ptr<codec::H264Encoder> encoder_;
  std::unique_ptr<codec::H264Decoder> decoder_;
  bool in_damage_ = false;  // h264: the last frame decoded with errors
  bool glitch_done_ = false;
  int corrupt_left_ = -1;  // -1: the fault has not begun
  int corrupt_next_ = 0;
  bool dropout_logged_ = false, freeze_logged_ = false;
  std::deque<Arrived<ImuSample>> imu_;
  std::deque<Arrived<NavdataSample>> navdata_;
  std::deque<Arrived<SonarSample>> sonar_;
  std::deque<DeliveredFrame> frames_;
  std::vector<std::string> notices_;
};

}  // namespace imav::sim
