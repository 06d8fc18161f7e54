// The AR.Drone 2.0's video link in software: every frame through a real H.264 codec from Debian
// (libavcodec's libx264 encoder, libavcodec's own h264 decoder), as on the drone. ROS-free.
//
//   H264Encoder  RGB8 frame (rows top-down, any stride) -> one packet (an Annex B access unit)
//   H264Decoder  packet -> RGB8 frame, or the reason there is none; reports the frames decoded
//                with errors (after a lost or damaged packet) until the next IDR frame
//   ThroughCodec a frame sequence and a packet-drop mask -> the packets and the decoded frames
//
// Settings (H264Options; why each default, in README.md): 640x360, 30 fps, 4000 kbit/s (the
// ardrone_autonomy driver's default), baseline profile, x264 preset ultrafast, tune zerolatency (one
// packet out for each frame in, at once), an IDR frame every 30 frames, one thread.
//
// Keyframe interval: no public source we found states the AR.Drone 2.0's (the SDK's PaVE header
// only tells IDR, I and P frames apart, and the driver's parameters have no GOP size). We choose
// 30 frames, one second at the live 30 fps: the usual interval of a live stream, and it bounds what
// a lost packet costs to at most one second of damaged picture, within the 0.1 s to 2 s gaps users
// of the real drone report (docs/background/ardrone.md).
//
// Determinism: one thread, no sliced threads, no lookahead, no scene-cut detection, x264's
// deterministic flag, the decoder single-threaded and bit-exact, and integer colour conversion of
// our own: the same frames and the same drop pattern give the same packets and decoded bytes on
// every run (h264_test: Drops.SameInputAndDropsGiveIdenticalBytes, AFreshProcessGivesTheSameBytes).
//
// Colour: RGB8 <-> YUV 4:2:0 8-bit, ITU-R BT.601 matrix, limited ("TV") range (Y 16..235,
// Cb/Cr 16..240), as H.264 streams from a camera are; the stream's VUI says so (SMPTE 170M,
// limited range). Chroma is the 2x2 box average of the RGB pixels on encoding and is repeated over
// its 2x2 block on decoding (nearest neighbour). Our own integer code, not libswscale, so the
// bytes cannot depend on the SIMD path a CPU takes.
//
// Errors: bad options or inputs throw CodecError, whose text names the field and what is wrong.
// A packet that cannot be decoded never throws: the decoder reports it in DecodedFrame.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace imav::codec {

class CodecError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct H264Options {
  int width = 640;             // even, 16..4096 (the drone's live modes: 640x360, 1280x720)
  int height = 360;            // even, 16..4096
  int fps = 30;                // 1..120; packets are stamped frame_index / fps seconds
  int bitrate_kbps = 4000;     // 50..100000; average rate, also the VBV maxrate (buffer: 1 s)
  std::string profile = "baseline";  // baseline, main or high (the drone streams baseline)
  std::string preset = "ultrafast";  // an x264 preset: ultrafast ... placebo
  int keyframe_interval = 30;  // frames from one IDR frame to the next, 1..3000 (see above)
  int threads = 1;             // must be 1: more would make packets lag frames (and slices vary)
};

// Throws CodecError naming the first bad field, e.g. "H264Options.width: 641 is odd (YUV 4:2:0
// needs even sizes)".
void Validate(const H264Options& options);

// An RGB8 image: 3 bytes a pixel (R, G, B), rows top-down, `stride` bytes from one row to the next.
struct RgbView {
  const std::uint8_t* data = nullptr;
  int width = 0;
  int height = 0;
  std::size_t stride = 0;  // >= 3 * width
};

// An owned RGB8 image with rows packed (stride = 3 * width).
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> data;
  RgbImage() = default;
  RgbImage(int w, int h) : width(w), height(h), data(static_cast<std::size_t>(w) * h * 3) {}
  RgbView View() const { return {data.data(), width, height, static_cast<std::size_t>(width) * 3}; }
  bool empty() const { return data.empty(); }
};

// H.264 NAL unit types (ITU-T H.264 Table 7-1) that an x264 baseline stream holds.
enum NalType : int {
  kNalSlice = 1,     // coded slice of a non-IDR picture (P slices here)
  kNalIdrSlice = 5,  // coded slice of an IDR picture (I slices)
  kNalSei = 6,       // x264 writes its version and settings in the first IDR frame's SEI
  kNalSps = 7,
  kNalPps = 8,
  kNalAud = 9,
};

// One NAL unit of an Annex B byte stream (start codes 00 00 01 or 00 00 00 01).
struct NalUnit {
  int type = 0;            // nal_unit_type, 5 bits
  int ref_idc = 0;         // nal_ref_idc, 2 bits
  std::size_t offset = 0;  // of the NAL header byte, in the parsed buffer
  std::size_t size = 0;    // header and payload, up to the next start code (trailing zeros cut)
  // For slices (types 1 and 5): slice_type mod 5 from the slice header (0 P, 1 B, 2 I, 3 SP,
  // 4 SI); -1 for other NAL units or a header too short to read.
  int slice_type = -1;
};

// Splits an Annex B buffer into its NAL units and reads each one's header (and a slice's type).
// Never reads outside [data, data + size); bytes before the first start code are skipped.
std::vector<NalUnit> ParseAnnexB(const std::uint8_t* data, std::size_t size);

// One access unit (one frame) of the stream, in Annex B form.
struct Packet {
  std::int64_t frame_index = 0;  // 0, 1, 2, ... in encoding order (= display order: no B frames)
  bool keyframe = false;         // holds an IDR slice (SPS and PPS come with it)
  std::vector<int> nal_types;    // the NAL units' types, in stream order (e.g. 7 8 6 5, then 1)
  std::vector<std::uint8_t> data;
};

class H264Encoder {
 public:
  // Opens libavcodec's "libx264" encoder with `options` (Validate()d). Throws CodecError when
  // libavcodec has no libx264 encoder or refuses the settings.
  explicit H264Encoder(const H264Options& options = {});
  ~H264Encoder();
  H264Encoder(const H264Encoder&) = delete;
  H264Encoder& operator=(const H264Encoder&) = delete;

  // Encodes the next frame (frame_index = the number of frames encoded before it). Throws
  // CodecError when the frame's size differs from the options', data is null or the stride is
  // short.
  Packet Encode(const RgbView& frame);

  const H264Options& options() const;
  std::int64_t frames_encoded() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

enum class FrameStatus {
  kOk,                 // decoded from an intact chain of packets since an IDR frame
  kDecodedWithErrors,  // a picture, but a packet since the last good IDR frame was lost or
                       // damaged, or this one was: concealed or wrongly predicted blocks
  kNoPicture,          // nothing to show: the packet was lost, or could not be decoded at all
};

const char* ToString(FrameStatus status);

struct DecodedFrame {
  std::int64_t frame_index = 0;
  FrameStatus status = FrameStatus::kNoPicture;
  bool keyframe = false;  // the packet held an IDR slice
  RgbImage image;         // width x height of the decoder; empty when kNoPicture
  // Empty when kOk; otherwise why, as the drone's SDK words it ("Decoding failed for a P frame:
  // frame 41 was lost; errors last until the next IDR frame"), with libavcodec's own messages.
  std::string error;
};

class H264Decoder {
 public:
  // libavcodec's h264 decoder, one thread, bit-exact, error concealment on (its default: guess
  // motion vectors, deblock), corrupt pictures output. Frames of another size are refused.
  H264Decoder(int width, int height);
  explicit H264Decoder(const H264Options& options) : H264Decoder(options.width, options.height) {}
  ~H264Decoder();
  H264Decoder(const H264Decoder&) = delete;
  H264Decoder& operator=(const H264Decoder&) = delete;

  // Decodes one packet. A frame_index that does not follow the previous packet's means packets
  // were lost in between. Truncated, garbage or empty packets give kNoPicture or
  // kDecodedWithErrors with the reason; never an exception, never a crash.
  DecodedFrame Decode(const std::uint8_t* data, std::size_t size, std::int64_t frame_index);
  DecodedFrame Decode(const Packet& packet) {
    return Decode(packet.data.data(), packet.data.size(), packet.frame_index);
  }

  int width() const;
  int height() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct ThroughCodecResult {
  std::vector<Packet> packets;       // every frame's packet, the dropped ones too
  std::vector<DecodedFrame> frames;  // one per input frame; a dropped one is kNoPicture
  std::size_t bytes_sent = 0;        // bytes of the packets that were not dropped
};

// Encodes `frames` in order, drops the packets whose `drop[i]` is true (as the drone's WiFi link
// loses them), decodes the rest. `drop` is empty (no drops) or one entry per frame. Throws
// CodecError on bad options, frames of the wrong size, or a mask of the wrong length.
ThroughCodecResult ThroughCodec(const H264Options& options, const std::vector<RgbView>& frames,
                                const std::vector<bool>& drop = {});

// The colour conversion the codec uses (BT.601, limited range, see above), exposed for tests and
// for anyone who needs the same planes: Y is width x height, Cb and Cr (width/2) x (height/2),
// each plane with its own stride. Even sizes only (CodecError otherwise).
void RgbToYuv420(const RgbView& rgb, std::uint8_t* y, std::size_t y_stride, std::uint8_t* cb,
                 std::size_t cb_stride, std::uint8_t* cr, std::size_t cr_stride);
void Yuv420ToRgb(const std::uint8_t* y, std::size_t y_stride, const std::uint8_t* cb,
                 std::size_t cb_stride, const std::uint8_t* cr, std::size_t cr_stride, int width,
                 int height, RgbImage* rgb);

}  // namespace imav::codec
