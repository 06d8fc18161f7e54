// The H.264 link: libavcodec's libx264 encoder and h264 decoder, our colour conversion and NAL
// parser (h264.h says what and why).
#include "imav_codec/h264.h"

#include <algorithm>
#include <cstdarg>
#include <cstring>
#include <mutex>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavutil/frame.h>
#include <libavutil/log.h>
#include <libavutil/opt.h>
}

namespace imav::codec {
namespace {

// ---------------------------------------------------------------------------------------------
// libavcodec's log. Messages emitted while one of our calls runs (on that thread: all our codecs
// run on the caller's thread) go to that call's sink, so a decode can report them; every other
// message goes to libavutil's default callback unchanged.

struct LogSink {
  std::vector<std::string> errors;  // AV_LOG_ERROR and worse
  std::vector<std::string> notes;   // warnings and info (e.g. "concealing ... errors")
};

thread_local LogSink* t_sink = nullptr;

void LogCallback(void* avcl, int level, const char* fmt, va_list vl) {
  LogSink* sink = t_sink;
  if (sink == nullptr) {
    av_log_default_callback(avcl, level, fmt, vl);
    return;
  }
  if (level > AV_LOG_INFO) return;
  char line[1024];
  int print_prefix = 0;  // no "[h264 @ 0x...]": an address would make reports differ between runs
  av_log_format_line2(avcl, level, fmt, vl, line, sizeof line, &print_prefix);
  std::string text(line);
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r' || text.back() == ' ')) {
    text.pop_back();
  }
  if (text.empty()) return;
  const AVClass* cls = avcl != nullptr ? *static_cast<const AVClass* const*>(avcl) : nullptr;
  if (cls != nullptr && cls->item_name != nullptr) text = std::string(cls->item_name(avcl)) + ": " + text;
  (level <= AV_LOG_ERROR ? sink->errors : sink->notes).push_back(std::move(text));
}

class ScopedLog {
 public:
  explicit ScopedLog(LogSink* sink) : previous_(t_sink) {
    static std::once_flag installed;
    std::call_once(installed, [] { av_log_set_callback(LogCallback); });
    t_sink = sink;
  }
  ~ScopedLog() { t_sink = previous_; }
  ScopedLog(const ScopedLog&) = delete;
  ScopedLog& operator=(const ScopedLog&) = delete;

 private:
  LogSink* previous_;
};

std::string Join(const std::vector<std::string>& lines) {
  std::string out;
  for (const std::string& l : lines) out += (out.empty() ? "" : "; ") + l;
  return out;
}

std::string AvError(int code) {
  char buf[AV_ERROR_MAX_STRING_SIZE] = {0};
  av_strerror(code, buf, sizeof buf);
  return buf;
}

// ---------------------------------------------------------------------------------------------
// Validation.

constexpr int kMinSide = 16;
constexpr int kMaxSide = 4096;

void CheckSize(const std::string& what, int value) {
  if (value < kMinSide || value > kMaxSide) {
    throw CodecError(what + ": " + std::to_string(value) + " is outside " + std::to_string(kMinSide) +
                     ".." + std::to_string(kMaxSide));
  }
  if (value % 2 != 0) {
    throw CodecError(what + ": " + std::to_string(value) + " is odd (YUV 4:2:0 needs even sizes)");
  }
}

void CheckRange(const std::string& what, int value, int lo, int hi) {
  if (value < lo || value > hi) {
    throw CodecError(what + ": " + std::to_string(value) + " is outside " + std::to_string(lo) + ".." +
                     std::to_string(hi));
  }
}

void CheckOneOf(const std::string& what, const std::string& value, const std::vector<std::string>& allowed) {
  if (std::find(allowed.begin(), allowed.end(), value) != allowed.end()) return;
  std::string list;
  for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
  throw CodecError(what + ": \"" + value + "\" is not one of " + list);
}

void CheckView(const RgbView& v, int width, int height, const std::string& what) {
  if (v.data == nullptr) throw CodecError(what + ".data: null");
  if (v.width != width || v.height != height) {
    throw CodecError(what + ": " + std::to_string(v.width) + "x" + std::to_string(v.height) +
                     ", the codec's size is " + std::to_string(width) + "x" + std::to_string(height));
  }
  if (v.stride < static_cast<std::size_t>(width) * 3) {
    throw CodecError(what + ".stride: " + std::to_string(v.stride) + " bytes is less than 3 * width = " +
                     std::to_string(width * 3));
  }
}

// ---------------------------------------------------------------------------------------------
// Annex B and slice headers.

// Reads bits of a NAL unit's payload, dropping emulation-prevention bytes (00 00 03 -> 00 00).
class RbspReader {
 public:
  RbspReader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  bool Bit(int* bit) {
    if (bits_left_ == 0) {
      if (pos_ >= size_) return false;
      std::uint8_t byte = data_[pos_++];
      if (zeros_ >= 2 && byte == 3) {  // emulation prevention
        zeros_ = 0;
        if (pos_ >= size_) return false;
        byte = data_[pos_++];
      }
      zeros_ = byte == 0 ? zeros_ + 1 : 0;
      byte_ = byte;
      bits_left_ = 8;
    }
    --bits_left_;
    *bit = (byte_ >> bits_left_) & 1;
    return true;
  }

  // Exp-Golomb ue(v) (H.264 9.1).
  bool Ue(std::uint32_t* value) {
    int zeros = 0;
    int bit = 0;
    while (true) {
      if (!Bit(&bit)) return false;
      if (bit) break;
      if (++zeros > 31) return false;
    }
    std::uint64_t suffix = 0;
    for (int i = 0; i < zeros; ++i) {
      if (!Bit(&bit)) return false;
      suffix = (suffix << 1) | static_cast<std::uint64_t>(bit);
    }
    *value = static_cast<std::uint32_t>((std::uint64_t{1} << zeros) - 1 + suffix);
    return true;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
  int zeros_ = 0;
  std::uint8_t byte_ = 0;
  int bits_left_ = 0;
};

// The position after the next start code at or after `from`, or `size` when there is none.
std::size_t NextStart(const std::uint8_t* d, std::size_t size, std::size_t from, std::size_t* code_at) {
  for (std::size_t i = from; i + 2 < size; ++i) {
    if (d[i] == 0 && d[i + 1] == 0 && d[i + 2] == 1) {
      *code_at = i;
      return i + 3;
    }
  }
  *code_at = size;
  return size;
}

// ---------------------------------------------------------------------------------------------
// Colour (BT.601, limited range), 16-bit fixed point. Forward, from the matrix with Kr = 0.299,
// Kb = 0.114 scaled to 219 (luma) and 224 (chroma) levels of 255:
//   Y  =  16 + ( 65.481 R + 128.553 G +  24.966 B) / 255
//   Cb = 128 + (-37.797 R -  74.203 G + 112.0   B) / 255
//   Cr = 128 + (112.0   R -  93.786 G -  18.214 B) / 255
// Inverse (Y' = Y - 16, U = Cb - 128, V = Cr - 128):
//   R = 1.164383 Y' + 1.596027 V;  G = 1.164383 Y' - 0.391762 U - 0.812968 V;
//   B = 1.164383 Y' + 2.017232 U
// Chroma coefficients are rounded so that each row sums to 0 (grey stays at 128 exactly).

constexpr int kYR = 16829, kYG = 33039, kYB = 6416;
constexpr int kUR = -9714, kUG = -19070, kUB = 28784;
constexpr int kVR = 28784, kVG = -24103, kVB = -4681;
constexpr int kC = 76309, kRV = 104597, kGU = 25675, kGV = 53279, kBU = 132201;

inline std::uint8_t LumaOf(const std::uint8_t* p) {
  return static_cast<std::uint8_t>((kYR * p[0] + kYG * p[1] + kYB * p[2] + (16 << 16) + (1 << 15)) >> 16);
}

inline std::uint8_t Clamp8(int v) { return static_cast<std::uint8_t>(v < 0 ? 0 : (v > 255 ? 255 : v)); }

}  // namespace

// ---------------------------------------------------------------------------------------------

void Validate(const H264Options& o) {
  CheckSize("H264Options.width", o.width);
  CheckSize("H264Options.height", o.height);
  CheckRange("H264Options.fps", o.fps, 1, 120);
  CheckRange("H264Options.bitrate_kbps", o.bitrate_kbps, 50, 100000);
  CheckOneOf("H264Options.profile", o.profile, {"baseline", "main", "high"});
  CheckOneOf("H264Options.preset", o.preset,
             {"ultrafast", "superfast", "veryfast", "faster", "fast", "medium", "slow", "slower",
              "veryslow", "placebo"});
  CheckRange("H264Options.keyframe_interval", o.keyframe_interval, 1, 3000);
  if (o.threads != 1) {
    throw CodecError("H264Options.threads: " + std::to_string(o.threads) +
                     "; must be 1 (x264's frame threads delay packets behind frames, and the "
                     "lockstep simulation needs one packet per frame, the same on every run)");
  }
}

std::vector<NalUnit> ParseAnnexB(const std::uint8_t* data, std::size_t size) {
  std::vector<NalUnit> units;
  if (data == nullptr || size < 4) return units;
  std::size_t code_at = 0;
  std::size_t start = NextStart(data, size, 0, &code_at);
  while (start < size) {
    std::size_t next_code = 0;
    const std::size_t next_start = NextStart(data, size, start, &next_code);
    std::size_t end = next_code;
    while (end > start && data[end - 1] == 0) --end;  // trailing_zero_8bits, a 4-byte start code's 00
    if (end > start) {
      NalUnit u;
      u.offset = start;
      u.size = end - start;
      u.ref_idc = (data[start] >> 5) & 3;
      u.type = data[start] & 31;
      if (u.type == kNalSlice || u.type == kNalIdrSlice) {
        RbspReader r(data + start + 1, u.size - 1);
        std::uint32_t first_mb = 0;
        std::uint32_t slice_type = 0;
        if (r.Ue(&first_mb) && r.Ue(&slice_type) && slice_type <= 9) u.slice_type = static_cast<int>(slice_type % 5);
      }
      units.push_back(u);
    }
    start = next_start;
  }
  return units;
}

const char* ToString(FrameStatus status) {
  switch (status) {
    case FrameStatus::kOk:
      return "ok";
    case FrameStatus::kDecodedWithErrors:
      return "decoded with errors";
    case FrameStatus::kNoPicture:
      return "no picture";
  }
  return "?";
}

void RgbToYuv420(const RgbView& rgb, std::uint8_t* y, std::size_t y_stride, std::uint8_t* cb,
                 std::size_t cb_stride, std::uint8_t* cr, std::size_t cr_stride) {
  CheckSize("RgbToYuv420: width", rgb.width);
  CheckSize("RgbToYuv420: height", rgb.height);
  CheckView(rgb, rgb.width, rgb.height, "RgbToYuv420: rgb");
  if (y == nullptr || cb == nullptr || cr == nullptr) throw CodecError("RgbToYuv420: a plane is null");
  const int cw = rgb.width / 2;
  for (int j = 0; j < rgb.height / 2; ++j) {
    const std::uint8_t* r0 = rgb.data + static_cast<std::size_t>(2 * j) * rgb.stride;
    const std::uint8_t* r1 = r0 + rgb.stride;
    std::uint8_t* y0 = y + static_cast<std::size_t>(2 * j) * y_stride;
    std::uint8_t* y1 = y0 + y_stride;
    std::uint8_t* u = cb + static_cast<std::size_t>(j) * cb_stride;
    std::uint8_t* v = cr + static_cast<std::size_t>(j) * cr_stride;
    for (int i = 0; i < cw; ++i) {
      const std::uint8_t* a = r0 + 6 * i;
      const std::uint8_t* b = r1 + 6 * i;
      y0[2 * i] = LumaOf(a);
      y0[2 * i + 1] = LumaOf(a + 3);
      y1[2 * i] = LumaOf(b);
      y1[2 * i + 1] = LumaOf(b + 3);
      const int R = a[0] + a[3] + b[0] + b[3];  // sums of the 2x2 block: /4 folded into the shift
      const int G = a[1] + a[4] + b[1] + b[4];
      const int B = a[2] + a[5] + b[2] + b[5];
      u[i] = static_cast<std::uint8_t>((kUR * R + kUG * G + kUB * B + (128 << 18) + (1 << 17)) >> 18);
      v[i] = static_cast<std::uint8_t>((kVR * R + kVG * G + kVB * B + (128 << 18) + (1 << 17)) >> 18);
    }
  }
}

void Yuv420ToRgb(const std::uint8_t* y, std::size_t y_stride, const std::uint8_t* cb,
                 std::size_t cb_stride, const std::uint8_t* cr, std::size_t cr_stride, int width,
                 int height, RgbImage* rgb) {
  CheckSize("Yuv420ToRgb: width", width);
  CheckSize("Yuv420ToRgb: height", height);
  if (y == nullptr || cb == nullptr || cr == nullptr || rgb == nullptr) {
    throw CodecError("Yuv420ToRgb: a plane or the output is null");
  }
  if (rgb->width != width || rgb->height != height || rgb->data.size() != static_cast<std::size_t>(width) * height * 3) {
    *rgb = RgbImage(width, height);
  }
  // From tables: Y's term carries the rounding (2^15) and a bias (512 << 16) that keeps every sum
  // positive, so a sum's top bits index the clamping table directly (x >> 16 rounds to nearest).
  struct Tables {
    int y[256], rv[256], gu[256], gv[256], bu[256];
    std::uint8_t clip[1024];  // [(sum >> 16) - 128] = clamp((sum >> 16) - 512)
    Tables() {
      for (int i = 0; i < 256; ++i) {
        y[i] = kC * (i - 16) + (512 << 16) + (1 << 15);
        rv[i] = kRV * (i - 128);
        gu[i] = -kGU * (i - 128);
        gv[i] = -kGV * (i - 128);
        bu[i] = kBU * (i - 128);
      }
      for (int i = 0; i < 1024; ++i) clip[i] = Clamp8(i - 384);
    }
  };
  static const Tables t;
  for (int row = 0; row < height; ++row) {
    const std::uint8_t* yr = y + static_cast<std::size_t>(row) * y_stride;
    const std::uint8_t* ur = cb + static_cast<std::size_t>(row / 2) * cb_stride;
    const std::uint8_t* vr = cr + static_cast<std::size_t>(row / 2) * cr_stride;
    std::uint8_t* out = rgb->data.data() + static_cast<std::size_t>(row) * width * 3;
    for (int i = 0; i < width / 2; ++i) {  // one chroma sample, two pixels
      const int u = ur[i];
      const int v = vr[i];
      const int r = t.rv[v];
      const int g = t.gu[u] + t.gv[v];
      const int b = t.bu[u];
      const int c0 = t.y[yr[2 * i]];
      const int c1 = t.y[yr[2 * i + 1]];
      std::uint8_t* px = out + 6 * i;
      px[0] = t.clip[((c0 + r) >> 16) - 128];
      px[1] = t.clip[((c0 + g) >> 16) - 128];
      px[2] = t.clip[((c0 + b) >> 16) - 128];
      px[3] = t.clip[((c1 + r) >> 16) - 128];
      px[4] = t.clip[((c1 + g) >> 16) - 128];
      px[5] = t.clip[((c1 + b) >> 16) - 128];
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Encoder.

struct H264Encoder::Impl {
  H264Options options;
  AVCodecContext* ctx = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  std::int64_t next_index = 0;

  ~Impl() {
    LogSink discard;  // x264's closing statistics
    ScopedLog log(&discard);
    avcodec_free_context(&ctx);
    av_frame_free(&frame);
    av_packet_free(&packet);
  }
};

H264Encoder::H264Encoder(const H264Options& options) : impl_(std::make_unique<Impl>()) {
  Validate(options);
  Impl& m = *impl_;
  m.options = options;
  LogSink log_sink;
  ScopedLog log(&log_sink);
  const AVCodec* codec = avcodec_find_encoder_by_name("libx264");
  if (codec == nullptr) {
    throw CodecError("H264Encoder: this libavcodec has no \"libx264\" encoder (Debian's libavcodec59 "
                     "has it; scripts/debian-packages.txt installs libavcodec-dev)");
  }
  m.ctx = avcodec_alloc_context3(codec);
  m.frame = av_frame_alloc();
  m.packet = av_packet_alloc();
  if (m.ctx == nullptr || m.frame == nullptr || m.packet == nullptr) throw CodecError("H264Encoder: out of memory");
  AVCodecContext* c = m.ctx;
  c->width = options.width;
  c->height = options.height;
  c->pix_fmt = AV_PIX_FMT_YUV420P;
  c->sample_aspect_ratio = AVRational{1, 1};
  c->time_base = AVRational{1, options.fps};
  c->framerate = AVRational{options.fps, 1};
  c->bit_rate = static_cast<std::int64_t>(options.bitrate_kbps) * 1000;
  c->rc_max_rate = c->bit_rate;     // VBV: at most the link's rate ...
  c->rc_buffer_size = static_cast<int>(c->bit_rate);  // ... over a one-second buffer
  c->gop_size = options.keyframe_interval;
  c->keyint_min = options.keyframe_interval;
  c->max_b_frames = 0;
  c->thread_count = 1;
  c->thread_type = 0;
  c->flags |= AV_CODEC_FLAG_CLOSED_GOP;
  c->color_range = AVCOL_RANGE_MPEG;
  c->colorspace = AVCOL_SPC_SMPTE170M;
  c->color_primaries = AVCOL_PRI_SMPTE170M;
  c->color_trc = AVCOL_TRC_SMPTE170M;
  const std::string x264_params =
      "threads=1:lookahead-threads=1:sliced-threads=0:sync-lookahead=0:rc-lookahead=0:scenecut=0:"
      "deterministic=1:repeat-headers=1:annexb=1";
  const std::pair<const char*, std::string> settings[] = {{"preset", options.preset},
                                                         {"tune", "zerolatency"},
                                                         {"profile", options.profile},
                                                         {"x264-params", x264_params}};
  for (const auto& [key, value] : settings) {
    const int ret = av_opt_set(c->priv_data, key, value.c_str(), 0);
    if (ret < 0) throw CodecError(std::string("H264Encoder: libx264 refused ") + key + "=" + value + ": " + AvError(ret));
  }
  const int ret = avcodec_open2(c, codec, nullptr);
  if (ret < 0) {
    throw CodecError("H264Encoder: libx264 did not open (" + AvError(ret) + ")" +
                     (log_sink.errors.empty() ? "" : ": " + Join(log_sink.errors)));
  }
  m.frame->format = AV_PIX_FMT_YUV420P;
  m.frame->width = options.width;
  m.frame->height = options.height;
  if (av_frame_get_buffer(m.frame, 0) < 0) throw CodecError("H264Encoder: out of memory");
}

H264Encoder::~H264Encoder() = default;

const H264Options& H264Encoder::options() const { return impl_->options; }
std::int64_t H264Encoder::frames_encoded() const { return impl_->next_index; }

Packet H264Encoder::Encode(const RgbView& rgb) {
  Impl& m = *impl_;
  CheckView(rgb, m.options.width, m.options.height, "H264Encoder::Encode: frame");
  LogSink log_sink;
  ScopedLog log(&log_sink);
  if (av_frame_make_writable(m.frame) < 0) throw CodecError("H264Encoder::Encode: out of memory");
  RgbToYuv420(rgb, m.frame->data[0], m.frame->linesize[0], m.frame->data[1], m.frame->linesize[1],
              m.frame->data[2], m.frame->linesize[2]);
  m.frame->pts = m.next_index;
  int ret = avcodec_send_frame(m.ctx, m.frame);
  if (ret < 0) {
    throw CodecError("H264Encoder::Encode: frame " + std::to_string(m.next_index) + " refused (" + AvError(ret) +
                     ")" + (log_sink.errors.empty() ? "" : ": " + Join(log_sink.errors)));
  }
  Packet out;
  out.frame_index = m.next_index;
  int packets = 0;
  while ((ret = avcodec_receive_packet(m.ctx, m.packet)) >= 0) {
    ++packets;
    out.data.assign(m.packet->data, m.packet->data + m.packet->size);
    av_packet_unref(m.packet);
  }
  if (ret != AVERROR(EAGAIN) || packets != 1) {
    throw CodecError("H264Encoder::Encode: frame " + std::to_string(m.next_index) + " gave " +
                     std::to_string(packets) + " packets, not 1 (" + AvError(ret) + ")" +
                     (log_sink.errors.empty() ? "" : ": " + Join(log_sink.errors)));
  }
  for (const NalUnit& u : ParseAnnexB(out.data.data(), out.data.size())) {
    out.nal_types.push_back(u.type);
    out.keyframe = out.keyframe || u.type == kNalIdrSlice;
  }
  ++m.next_index;
  return out;
}

// ---------------------------------------------------------------------------------------------
// Decoder.

struct H264Decoder::Impl {
  int width = 0;
  int height = 0;
  AVCodecContext* ctx = nullptr;
  AVPacket* packet = nullptr;
  AVFrame* frame = nullptr;
  AVFrame* shown = nullptr;
  bool have_previous = false;
  std::int64_t previous_index = 0;
  // Why the pictures are damaged; empty while the chain of packets since the last IDR frame that
  // decoded cleanly is intact. A stream starts damaged: there is nothing to predict from.
  std::string damage = "no IDR frame received yet";

  // Records why the pictures are damaged; the first cause since the last good IDR frame stays.
  void Damage(const std::string& cause) {
    if (damage.empty()) damage = cause;
  }

  ~Impl() {
    LogSink discard;
    ScopedLog log(&discard);
    avcodec_free_context(&ctx);
    av_packet_free(&packet);
    av_frame_free(&frame);
    av_frame_free(&shown);
  }
};

H264Decoder::H264Decoder(int width, int height) : impl_(std::make_unique<Impl>()) {
  CheckSize("H264Decoder: width", width);
  CheckSize("H264Decoder: height", height);
  Impl& m = *impl_;
  m.width = width;
  m.height = height;
  LogSink log_sink;
  ScopedLog log(&log_sink);
  const AVCodec* codec = avcodec_find_decoder(AV_CODEC_ID_H264);
  if (codec == nullptr) throw CodecError("H264Decoder: this libavcodec has no H.264 decoder");
  m.ctx = avcodec_alloc_context3(codec);
  m.packet = av_packet_alloc();
  m.frame = av_frame_alloc();
  m.shown = av_frame_alloc();
  if (m.ctx == nullptr || m.packet == nullptr || m.frame == nullptr || m.shown == nullptr) {
    throw CodecError("H264Decoder: out of memory");
  }
  m.ctx->thread_count = 1;
  m.ctx->thread_type = 0;
  m.ctx->flags |= AV_CODEC_FLAG_LOW_DELAY | AV_CODEC_FLAG_OUTPUT_CORRUPT | AV_CODEC_FLAG_BITEXACT;
  const int ret = avcodec_open2(m.ctx, codec, nullptr);
  if (ret < 0) {
    throw CodecError("H264Decoder: the h264 decoder did not open (" + AvError(ret) + ")" +
                     (log_sink.errors.empty() ? "" : ": " + Join(log_sink.errors)));
  }
}

H264Decoder::~H264Decoder() = default;
int H264Decoder::width() const { return impl_->width; }
int H264Decoder::height() const { return impl_->height; }

DecodedFrame H264Decoder::Decode(const std::uint8_t* data, std::size_t size, std::int64_t frame_index) {
  Impl& m = *impl_;
  DecodedFrame out;
  out.frame_index = frame_index;
  const std::string name = "frame " + std::to_string(frame_index);

  // Packets lost since the previous one break the chain of references.
  if (m.have_previous && frame_index != m.previous_index + 1) {
    if (frame_index > m.previous_index + 1) {
      m.Damage(frame_index == m.previous_index + 2
                 ? "frame " + std::to_string(m.previous_index + 1) + " was lost"
                 : "frames " + std::to_string(m.previous_index + 1) + " to " +
                       std::to_string(frame_index - 1) + " were lost");
    } else {
      m.Damage(name + " came after frame " + std::to_string(m.previous_index) + " (out of order)");
    }
  }
  m.have_previous = true;
  m.previous_index = frame_index;

  const std::vector<NalUnit> units = ParseAnnexB(data, data == nullptr ? 0 : size);
  bool has_slice = false;
  for (const NalUnit& u : units) {
    out.keyframe = out.keyframe || u.type == kNalIdrSlice;
    has_slice = has_slice || u.type == kNalSlice || u.type == kNalIdrSlice;
  }
  const std::string kind = out.keyframe ? "an I frame" : (has_slice ? "a P frame" : "a frame");

  std::string failure;  // why this packet gave no picture
  std::vector<std::string> problems;  // errors in this packet's own decoding
  LogSink log_sink;
  if (data == nullptr || size == 0) {
    failure = "the packet is empty";
  } else if (units.empty()) {
    failure = "no H.264 start code in its " + std::to_string(size) + " bytes";
  } else if (size > static_cast<std::size_t>(INT32_MAX - AV_INPUT_BUFFER_PADDING_SIZE)) {
    failure = "the packet is too large (" + std::to_string(size) + " bytes)";
  } else {
    ScopedLog log(&log_sink);
    av_packet_unref(m.packet);
    if (av_new_packet(m.packet, static_cast<int>(size)) < 0) throw CodecError("H264Decoder: out of memory");
    std::memcpy(m.packet->data, data, size);
    m.packet->pts = frame_index;
    m.packet->dts = frame_index;
    int ret = avcodec_send_packet(m.ctx, m.packet);
    if (ret < 0) problems.push_back("libavcodec: " + AvError(ret));
    bool got = false;
    while ((ret = avcodec_receive_frame(m.ctx, m.frame)) >= 0) {
      // One packet gives one picture (low delay); should the decoder ever give more, the one
      // stamped with this packet's index is the one to show.
      if (!got || m.frame->pts == frame_index) {
        av_frame_unref(m.shown);
        av_frame_move_ref(m.shown, m.frame);
        got = true;
      } else {
        av_frame_unref(m.frame);
      }
    }
    for (const std::string& e : log_sink.errors) problems.push_back(e);
    if (!got) {
      failure = "the decoder gave no picture";
    } else if (m.shown->width != m.width || m.shown->height != m.height ||
               (m.shown->format != AV_PIX_FMT_YUV420P && m.shown->format != AV_PIX_FMT_YUVJ420P)) {
      failure = "the decoded picture is " + std::to_string(m.shown->width) + "x" + std::to_string(m.shown->height) +
                " (format " + std::to_string(m.shown->format) + "), the stream's is " + std::to_string(m.width) +
                "x" + std::to_string(m.height) + " YUV 4:2:0";
    } else {
      if ((m.shown->flags & AV_FRAME_FLAG_CORRUPT) != 0) problems.push_back("libavcodec: picture marked corrupt");
      if (m.shown->decode_error_flags != 0) {
        problems.push_back("libavcodec: decode error flags " + std::to_string(m.shown->decode_error_flags));
      }
      Yuv420ToRgb(m.shown->data[0], m.shown->linesize[0], m.shown->data[1], m.shown->linesize[1],
                  m.shown->data[2], m.shown->linesize[2], m.width, m.height, &out.image);
    }
    av_frame_unref(m.shown);
  }

  if (!failure.empty()) {
    out.image = RgbImage();
    const std::string before = m.damage;
    m.Damage(name + " could not be decoded");
    out.status = FrameStatus::kNoPicture;
    out.error = "Decoding failed for " + kind + " (" + name + "): " + failure;
    if (!before.empty()) out.error += "; pictures damaged: " + before;
    if (!problems.empty()) out.error += " (" + Join(problems) + ")";
    return out;
  }
  if (!problems.empty()) {
    m.Damage(name + " decoded with errors");
  } else if (out.keyframe) {
    m.damage.clear();  // an IDR frame that decoded cleanly: everything after it predicts from it
  }
  if (m.damage.empty()) {
    out.status = FrameStatus::kOk;
    return out;
  }
  out.status = FrameStatus::kDecodedWithErrors;
  out.error = "Decoding failed for " + kind + " (" + name + "): " + m.damage + "; errors last until the next IDR frame";
  if (!problems.empty()) out.error += " (" + Join(problems) + ")";
  if (!log_sink.notes.empty()) out.error += " [" + Join(log_sink.notes) + "]";
  return out;
}

// ---------------------------------------------------------------------------------------------

ThroughCodecResult ThroughCodec(const H264Options& options, const std::vector<RgbView>& frames,
                                const std::vector<bool>& drop) {
  Validate(options);
  if (!drop.empty() && drop.size() != frames.size()) {
    throw CodecError("ThroughCodec: drop has " + std::to_string(drop.size()) + " entries for " +
                     std::to_string(frames.size()) + " frames (give one per frame, or none)");
  }
  for (std::size_t i = 0; i < frames.size(); ++i) {
    CheckView(frames[i], options.width, options.height, "ThroughCodec: frames[" + std::to_string(i) + "]");
  }
  H264Encoder encoder(options);
  H264Decoder decoder(options);
  ThroughCodecResult result;
  result.packets.reserve(frames.size());
  result.frames.reserve(frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    result.packets.push_back(encoder.Encode(frames[i]));
    const Packet& p = result.packets.back();
    if (!drop.empty() && drop[i]) {
      DecodedFrame lost;
      lost.frame_index = p.frame_index;
      lost.keyframe = p.keyframe;
      lost.status = FrameStatus::kNoPicture;
      lost.error = "frame " + std::to_string(p.frame_index) + ": packet lost on the link";
      result.frames.push_back(std::move(lost));
      continue;
    }
    result.bytes_sent += p.data.size();
    result.frames.push_back(decoder.Decode(p));
  }
  return result;
}

}  // namespace imav::codec
