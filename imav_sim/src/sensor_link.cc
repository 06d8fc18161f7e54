#include "imav_sim/sensor_link.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "imav_codec/h264.h"

namespace imav::sim {
namespace {

// Random streams of the link (MixSeed's second argument), apart from the sensors' own.
enum Stream : uint64_t { kNavdataLinkStream = 20, kVideoLinkStream = 21, kFaultStream = 22 };

std::string Fmt(const char* format, double a, double b = 0.0) {
  char text[160];
  std::snprintf(text, sizeof(text), format, a, b);
  return text;
}

template <typename T>
void Move(std::deque<T>* from, double until, std::vector<T>* to) {
  while (!from->empty() && from->front().arrival <= until) {
    to->push_back(std::move(from->front()));
    from->pop_front();
  }
}

}  // namespace

void Delivery::Clear() {
  imu.clear();
  navdata.clear();
  sonar.clear();
  frames.clear();
  notices.clear();
}

std::string ValidateLink(const LinkParams& l, const FaultParams& f) {
  std::ostringstream e;
  auto non_negative = [&](double v, const char* name) {
    if (!(std::isfinite(v) && v >= 0)) e << name << " must be >= 0 and finite (is " << v << "); ";
  };
  non_negative(l.navdata.base, "navdata_latency");
  non_negative(l.navdata.jitter, "navdata_latency_jitter");
  non_negative(l.video.base, "video_latency");
  non_negative(l.video.jitter, "video_latency_jitter");
  non_negative(l.freeze_rate, "freeze_rate");
  if (!(l.frame_drop_rate >= 0 && l.frame_drop_rate < 1)) e << "frame_drop_rate must be in [0, 1); ";
  if (!(l.freeze_min > 0 && l.freeze_max >= l.freeze_min && std::isfinite(l.freeze_max))) {
    e << "freeze_min must be > 0 and freeze_max >= freeze_min; ";
  }
  if (l.h264) {
    codec::H264Options o;
    o.bitrate_kbps = l.bitrate_kbps;
    o.keyframe_interval = l.keyframe_interval;
    try {
      codec::Validate(o);
    } catch (const codec::CodecError& error) {
      e << error.what() << "; ";
    }
  }
  non_negative(f.imu_spike_rate, "fault_imu_spike_rate");
  non_negative(f.camera_freeze_s, "fault_camera_freeze_s");
  non_negative(f.navdata_dropout_s, "fault_navdata_dropout_s");
  if (!std::isfinite(f.imu_stamp_glitch)) e << "fault_imu_stamp_glitch must be finite; ";
  if (f.corrupt_images < 0) e << "fault_corrupt_images must be >= 0; ";
  for (double t : {f.imu_stamp_glitch_at, f.camera_freeze_at, f.corrupt_images_at, f.navdata_dropout_at}) {
    if (std::isnan(t)) e << "fault times must not be NaN; ";
  }
  return e.str();
}

SensorLink::SensorLink(const LinkParams& link, const FaultParams& faults, uint64_t seed, int width, int height)
    : link_(link),
      faults_(faults),
      width_(width),
      height_(height),
      navdata_rng_(MixSeed(seed, kNavdataLinkStream)),
      video_rng_(MixSeed(seed, kVideoLinkStream)),
      fault_rng_(MixSeed(seed, kFaultStream)) {}

SensorLink::~SensorLink() = default;

bool SensorLink::Transparent() const {
  const FaultParams none;
  return !link_.stamp_on_arrival && !link_.h264 && link_.navdata.base == 0 && link_.navdata.jitter == 0 && link_.video.base == 0 &&
         link_.video.jitter == 0 && link_.frame_drop_rate == 0 && link_.freeze_rate == 0 &&
         faults_.imu_spike_rate == 0 && faults_.imu_stamp_glitch_at < 0 && faults_.camera_freeze_at < 0 &&
         (faults_.corrupt_images_at < 0 || faults_.corrupt_images == 0) && faults_.navdata_dropout_at < 0;
}

// The arrival of data from moment t: late by the latency, after the stream's last arrival (a link
// delivers in order; a burst comes 0.1 ms apart, as a driver reading it stamps it).
double SensorLink::Arrival(double t, const StreamLatency& latency, std::mt19937_64& rng, double* last) {
  double arrival = t + latency.base;
  if (latency.jitter > 0) arrival += latency.jitter * uniform_(rng);
  if (*last >= 0.0 && arrival < *last) arrival = *last + 1e-4;
  *last = arrival;
  return arrival;
}

bool SensorLink::NavdataDropped(double t) const {
  return faults_.navdata_dropout_at >= 0 && t >= faults_.navdata_dropout_at &&
         t < faults_.navdata_dropout_at + faults_.navdata_dropout_s;
}

// The navdata packets of a period: one per moment that has an IMU, navdata or altitude sample (the
// driver takes all three from navdata), each arriving as one, in time order.
void SensorLink::NavdataPackets(const PeriodOutput& period) {
  std::vector<double> moments;
  for (const ImuSample& s : period.imu) moments.push_back(s.stamp);
  for (const NavdataSample& s : period.navdata) moments.push_back(s.stamp);
  for (const SonarSample& s : period.sonar) moments.push_back(s.stamp);
  std::sort(moments.begin(), moments.end());
  moments.erase(std::unique(moments.begin(), moments.end()), moments.end());
  packets_.clear();
  for (double t : moments) packets_.emplace_back(t, Arrival(t, link_.navdata, navdata_rng_, &last_navdata_arrival_));
}

double SensorLink::NavdataArrival(double t) const {
  const auto it = std::lower_bound(packets_.begin(), packets_.end(), std::make_pair(t, -1e300));
  return it != packets_.end() && it->first == t ? it->second : t;
}

void SensorLink::Push(PeriodOutput* period) {
  const auto stamp_of = [&](double t, double arrival) { return link_.stamp_on_arrival ? arrival : t; };
  NavdataPackets(*period);
  // Navdata and what the driver takes from it (the IMU, the altitude): one packet per sample.
  for (const ImuSample& s : period->imu) {
    if (NavdataDropped(s.stamp)) {
      if (!dropout_logged_) {
        notices_.push_back(Fmt("fault: navdata dropout of %.2f s from t=%.3f", faults_.navdata_dropout_s, s.stamp));
        dropout_logged_ = true;
      }
      continue;
    }
    Arrived<ImuSample> a{NavdataArrival(s.stamp), 0.0, s};
    a.stamp = stamp_of(s.stamp, a.arrival);
    const double imu_dt = last_imu_t_ > 0 ? s.stamp - last_imu_t_ : 0.0;
    last_imu_t_ = s.stamp;
    // Spikes: now and then one sample with one axis far off, as a glitching sensor gives them.
    if (faults_.imu_spike_rate > 0 && uniform_(fault_rng_) < faults_.imu_spike_rate * imu_dt) {
      const int axis = std::min(2, static_cast<int>(3 * uniform_(fault_rng_)));
      const double sign = uniform_(fault_rng_) < 0.5 ? -1.0 : 1.0;
      a.sample.angular_velocity[axis] += sign * faults_.imu_spike_gyro;
      a.sample.linear_acceleration[axis] += sign * faults_.imu_spike_accel;
      ++spikes_;
    }
    // The stamp glitch: one message stamped far from its neighbours.
    if (!glitch_done_ && faults_.imu_stamp_glitch_at >= 0 && s.stamp >= faults_.imu_stamp_glitch_at) {
      a.stamp += faults_.imu_stamp_glitch;
      glitch_done_ = true;
      notices_.push_back(Fmt("fault: the IMU message of t=%.3f stamped %+.2f s off", s.stamp, faults_.imu_stamp_glitch));
    }
    imu_.push_back(a);
  }
  for (const NavdataSample& s : period->navdata) {
    if (NavdataDropped(s.stamp)) continue;
    Arrived<NavdataSample> a{NavdataArrival(s.stamp), 0.0, s};
    a.stamp = stamp_of(s.stamp, a.arrival);
    navdata_.push_back(a);
  }
  for (const SonarSample& s : period->sonar) {
    if (NavdataDropped(s.stamp)) continue;
    Arrived<SonarSample> a{NavdataArrival(s.stamp), 0.0, s};
    a.stamp = stamp_of(s.stamp, a.arrival);
    sonar_.push_back(a);
  }
  if (!period->has_frame) return;
  CameraFrame& f = period->frame;
  const double t = f.stamp;
  const double frame_dt = last_frame_t_ > 0 ? t - last_frame_t_ : 0.0;
  last_frame_t_ = t;
  // A random freeze may begin with this frame; the freeze fault, at its time.
  if (t >= freeze_until_ && link_.freeze_rate > 0 && frame_dt > 0 &&
      uniform_(video_rng_) < 1.0 - std::exp(-link_.freeze_rate * frame_dt)) {
    const double length = link_.freeze_min + (link_.freeze_max - link_.freeze_min) * uniform_(video_rng_);
    freeze_until_ = t + length;
    notices_.push_back(Fmt("video freeze of %.2f s from t=%.3f", length, t));
  }
  const bool fault_freeze = faults_.camera_freeze_at >= 0 && t >= faults_.camera_freeze_at &&
                            t < faults_.camera_freeze_at + faults_.camera_freeze_s;
  if (fault_freeze && !freeze_logged_) {
    notices_.push_back(Fmt("fault: camera freeze of %.2f s from t=%.3f", faults_.camera_freeze_s, t));
    freeze_logged_ = true;
  }
  // The drone encodes every frame it captures; what the link loses is a packet.
  std::vector<uint8_t> packet;
  if (link_.h264 && f.rendered) {
    if (!encoder_) {
      codec::H264Options o;
      o.width = width_;
      o.height = height_;
      o.bitrate_kbps = link_.bitrate_kbps;
      o.keyframe_interval = link_.keyframe_interval;
      encoder_ = std::make_unique<codec::H264Encoder>(o);
      decoder_ = std::make_unique<codec::H264Decoder>(o);
    }
    codec::Packet p = encoder_->Encode({f.rgb.data(), width_, height_, 3 * static_cast<size_t>(width_)});
    packet = std::move(p.data);
    f.rgb.clear();
  }
  const bool dropped = link_.frame_drop_rate > 0 && uniform_(video_rng_) < link_.frame_drop_rate;
  if (t < freeze_until_ || fault_freeze || dropped) return;
  DeliveredFrame d{Arrival(t, link_.video, video_rng_, &last_video_arrival_), 0.0, std::move(f), Corruption::kNone,
                   std::move(packet)};
  if (!d.packet.empty()) d.packet_index = encoder_->frames_encoded() - 1;
  d.stamp = stamp_of(t, d.arrival);
  if (faults_.corrupt_images > 0 && faults_.corrupt_images_at >= 0 && t >= faults_.corrupt_images_at &&
      corrupt_left_ != 0) {
    if (corrupt_left_ < 0) {
      corrupt_left_ = faults_.corrupt_images;
      notices_.push_back(Fmt("fault: %.0f corrupt images from t=%.3f", faults_.corrupt_images, t));
    }
    static constexpr Corruption kinds[] = {Corruption::kWrongSize, Corruption::kWrongEncoding, Corruption::kTruncated};
    d.corruption = kinds[corrupt_next_++ % 3];
    --corrupt_left_;
  }
  frames_.push_back(std::move(d));
}

void SensorLink::Deliver(double until, Delivery* out) {
  out->Clear();
  Move(&imu_, until, &out->imu);
  Move(&navdata_, until, &out->navdata);
  Move(&sonar_, until, &out->sonar);
  while (!frames_.empty() && frames_.front().arrival <= until) {
    DeliveredFrame d = std::move(frames_.front());
    frames_.pop_front();
    if (!d.packet.empty()) {
      codec::DecodedFrame decoded = decoder_->Decode(d.packet.data(), d.packet.size(), d.packet_index);
      d.packet.clear();
      // Said once per episode of damage (the SDK's words: "Decoding failed for a P frame ..."), and
      // for every packet that gives no picture.
      if ((decoded.status == codec::FrameStatus::kDecodedWithErrors && !in_damage_) ||
          decoded.status == codec::FrameStatus::kNoPicture) {
        notices_.push_back(decoded.error);
      }
      in_damage_ = decoded.status != codec::FrameStatus::kOk;
      if (decoded.status == codec::FrameStatus::kNoPicture) {
        ++undecoded_;
        continue;  // the driver publishes nothing for it
      }
      d.decoded_with_errors = decoded.status == codec::FrameStatus::kDecodedWithErrors;
      damaged_ += d.decoded_with_errors;
      d.frame.rgb = std::move(decoded.image.data);
    }
    out->frames.push_back(std::move(d));
  }
  out->notices.swap(notices_);
  notices_.clear();
}

}  // namespace imav::sim
