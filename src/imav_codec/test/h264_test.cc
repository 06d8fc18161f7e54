// imav_codec: it is really Debian's x264 through libavcodec, at the drone's settings; bitrate and
// quality; what lost packets do; damaged input; determinism; 1280x720; bad options.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <random>
#include <string>

#include "imav_codec/h264.h"
#include "synthetic_video.h"

extern "C" {
#include <libavcodec/avcodec.h>
}

namespace imav::codec {
namespace {

using testing::Fnv1a;
using testing::Psnr;
using testing::SyntheticVideo;
using testing::Views;

H264Options Size(int width, int height) {
  H264Options o;
  o.width = width;
  o.height = height;
  return o;
}

// The picture a lossless codec would give: the frame through our colour conversion alone.
RgbImage ColourRoundTrip(const RgbImage& rgb) {
  std::vector<std::uint8_t> y(static_cast<std::size_t>(rgb.width) * rgb.height);
  std::vector<std::uint8_t> cb(y.size() / 4), cr(y.size() / 4);
  RgbToYuv420(rgb.View(), y.data(), rgb.width, cb.data(), rgb.width / 2, cr.data(), rgb.width / 2);
  RgbImage out;
  Yuv420ToRgb(y.data(), rgb.width, cb.data(), rgb.width / 2, cr.data(), rgb.width / 2, rgb.width, rgb.height, &out);
  return out;
}

// ---------------------------------------------------------------------------------------------
// A reader of our own for the SPS (H.264 7.3.2.1.1), independent of the library's parser.
class Bits {
 public:
  explicit Bits(std::vector<std::uint8_t> rbsp) : d_(std::move(rbsp)) {}
  unsigned U(int n) {
    unsigned v = 0;
    for (int i = 0; i < n; ++i) {
      v = (v << 1) | ((d_.at(pos_ / 8) >> (7 - pos_ % 8)) & 1u);
      ++pos_;
    }
    return v;
  }
  unsigned Ue() {
    int zeros = 0;
    while (U(1) == 0) ++zeros;
    return (1u << zeros) - 1 + U(zeros);
  }

 private:
  std::vector<std::uint8_t> d_;
  std::size_t pos_ = 0;
};

std::vector<std::uint8_t> Unescape(const std::uint8_t* p, std::size_t n) {
  std::vector<std::uint8_t> out;
  int zeros = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (zeros >= 2 && p[i] == 3) {
      zeros = 0;
      continue;
    }
    zeros = p[i] == 0 ? zeros + 1 : 0;
    out.push_back(p[i]);
  }
  return out;
}

struct Sps {
  unsigned profile_idc, constraint_flags, level_idc;
  int width, height;
};

Sps ParseSps(const std::uint8_t* nal, std::size_t size) {
  Bits b(Unescape(nal + 1, size - 1));
  Sps s{};
  s.profile_idc = b.U(8);
  s.constraint_flags = b.U(8);
  s.level_idc = b.U(8);
  b.Ue();  // seq_parameter_set_id
  EXPECT_TRUE(s.profile_idc == 66 || s.profile_idc == 77) << "no chroma_format_idc etc. to skip";
  b.Ue();  // log2_max_frame_num_minus4
  const unsigned poc_type = b.Ue();
  if (poc_type == 0) b.Ue();  // log2_max_pic_order_cnt_lsb_minus4
  EXPECT_NE(poc_type, 1u);
  b.Ue();    // max_num_ref_frames
  b.U(1);    // gaps_in_frame_num_value_allowed_flag
  const int w_mbs = static_cast<int>(b.Ue()) + 1;
  const int h_units = static_cast<int>(b.Ue()) + 1;
  const unsigned frame_mbs_only = b.U(1);
  if (!frame_mbs_only) b.U(1);
  b.U(1);  // direct_8x8_inference_flag
  int crop[4] = {0, 0, 0, 0};
  if (b.U(1)) {
    for (int& c : crop) c = static_cast<int>(b.Ue());
  }
  s.width = 16 * w_mbs - 2 * (crop[0] + crop[1]);
  s.height = 16 * h_units * (2 - static_cast<int>(frame_mbs_only)) - 2 * (crop[2] + crop[3]);
  return s;
}

// ---------------------------------------------------------------------------------------------
// Ten seconds (300 frames) of the synthetic video through the codec at a size, run once.
struct TenSeconds {
  std::vector<Packet> packets;
  std::vector<double> psnr_end_to_end;  // decoded vs the RGB frame rendered
  std::vector<double> psnr_codec;       // decoded vs the frame through colour conversion alone
  std::vector<FrameStatus> status;
  std::size_t bytes = 0;
  double kbps = 0;
};

const TenSeconds& RunTenSeconds(int width, int height) {
  static std::map<std::pair<int, int>, TenSeconds> runs;
  auto it = runs.find({width, height});
  if (it != runs.end()) return it->second;
  TenSeconds& run = runs[{width, height}];
  const H264Options options = Size(width, height);
  const SyntheticVideo video(width, height);
  H264Encoder encoder(options);
  H264Decoder decoder(options);
  const int frames = 10 * options.fps;
  for (int k = 0; k < frames; ++k) {
    const RgbImage frame = video.Frame(k);
    run.packets.push_back(encoder.Encode(frame.View()));
    run.bytes += run.packets.back().data.size();
    const DecodedFrame d = decoder.Decode(run.packets.back());
    run.status.push_back(d.status);
    run.psnr_end_to_end.push_back(Psnr(frame, d.image));
    run.psnr_codec.push_back(Psnr(ColourRoundTrip(frame), d.image));
  }
  run.kbps = run.bytes * 8.0 / 10.0 / 1000.0;
  return run;
}

void ExpectTenSecondsWithinTarget(int width, int height) {
  const TenSeconds& run = RunTenSeconds(width, height);
  std::printf("%dx%d, 300 frames: %.1f kbit/s over 10 s (target 4000)\n", width, height, run.kbps);
  EXPECT_NEAR(run.kbps, 4000.0, 400.0);
  // And no second of it far off: each second's rate within +-25 % (VBV keeps it near the link's).
  for (int s = 0; s < 10; ++s) {
    std::size_t bytes = 0;
    for (int k = 30 * s; k < 30 * s + 30; ++k) bytes += run.packets[k].data.size();
    EXPECT_NEAR(bytes * 8.0 / 1000.0, 4000.0, 1000.0) << "second " << s;
  }
}

struct Band {
  double min, mean, max;
};
Band BandOf(const std::vector<double>& v) {
  Band b{1e9, 0, -1e9};
  for (double x : v) b.min = std::min(b.min, x), b.max = std::max(b.max, x), b.mean += x / v.size();
  return b;
}

// ---------------------------------------------------------------------------------------------

TEST(Libavcodec, DebianBuildHasTheLibx264Encoder) {
  const AVCodec* x264 = avcodec_find_encoder_by_name("libx264");
  ASSERT_NE(x264, nullptr) << "libavcodec " << LIBAVCODEC_IDENT << " lacks libx264";
  EXPECT_EQ(x264->id, AV_CODEC_ID_H264);
  EXPECT_NE(std::string(avcodec_configuration()).find("--enable-libx264"), std::string::npos);
  std::printf("%s; %s\n", LIBAVCODEC_IDENT, x264->long_name);
}

TEST(AnnexB, ParsesStartCodesHeadersAndSliceTypes) {
  // 4-byte start code + SPS header, 3-byte start code + IDR slice (first_mb 0: '1', slice_type 7:
  // '0001000' -> I), 4-byte + P slice whose header holds an emulation prevention byte:
  // first_mb = 0 ... with 00 00 03 inside, then garbage after a start code with no payload.
  const std::vector<std::uint8_t> stream = {
      0, 0, 0, 1, 0x67, 0x42, 0x00, 0x1e,            // SPS (type 7, ref_idc 3)
      0, 0, 1, 0x65, 0x88, 0x80,                     // IDR: 1 0001000 0... = first_mb 0, type 7
      0, 0, 0, 1, 0x41, 0x00, 0x00, 0x03, 0x01,      // P: ue 0? '0000 0000 0000 0000 ...'
      0, 0, 1, 0x41, 0x9a,                           // P: 1 0011 010 = first_mb 0, slice_type 5 -> P
      0, 0, 1};
  const std::vector<NalUnit> units = ParseAnnexB(stream.data(), stream.size());
  ASSERT_EQ(units.size(), 4u);
  EXPECT_EQ(units[0].type, kNalSps);
  EXPECT_EQ(units[0].ref_idc, 3);
  EXPECT_EQ(units[0].offset, 4u);
  EXPECT_EQ(units[0].size, 4u);
  EXPECT_EQ(units[0].slice_type, -1);
  EXPECT_EQ(units[1].type, kNalIdrSlice);
  EXPECT_EQ(units[1].slice_type, 2);  // I
  EXPECT_EQ(units[2].type, kNalSlice);
  // 0x00 0x00 [03] 0x01: 24 zero bits then a 1: an Exp-Golomb code longer than the data allows
  // for slice_type: unreadable, not misread.
  EXPECT_EQ(units[2].slice_type, -1);
  EXPECT_EQ(units[3].type, kNalSlice);
  EXPECT_EQ(units[3].slice_type, 0);  // P
  EXPECT_TRUE(ParseAnnexB(nullptr, 10).empty());
  const std::uint8_t no_start[] = {1, 2, 3, 4, 5, 6};
  EXPECT_TRUE(ParseAnnexB(no_start, sizeof no_start).empty());
}

TEST(Stream, HoldsIdrAndPSlicesOfX264BaselineAtTheDronesSettings) {
  const TenSeconds& run = RunTenSeconds(640, 360);
  int idr = 0, p = 0;
  for (const Packet& packet : run.packets) {
    const std::vector<NalUnit> units = ParseAnnexB(packet.data.data(), packet.data.size());
    ASSERT_FALSE(units.empty());
    std::vector<int> types;
    for (const NalUnit& u : units) types.push_back(u.type);
    EXPECT_EQ(types, packet.nal_types) << "frame " << packet.frame_index;
    const bool key = packet.frame_index % 30 == 0;
    EXPECT_EQ(packet.keyframe, key) << "frame " << packet.frame_index;
    for (const NalUnit& u : units) {
      if (u.type == kNalIdrSlice) {
        EXPECT_TRUE(key);
        EXPECT_EQ(u.slice_type, 2) << "IDR slices are I slices";
        ++idr;
      } else if (u.type == kNalSlice) {
        EXPECT_FALSE(key);
        EXPECT_EQ(u.slice_type, 0) << "frame " << packet.frame_index << ": a P slice (no B in baseline)";
        ++p;
      } else {
        EXPECT_TRUE(key) << "only IDR access units carry SPS, PPS, SEI";
        EXPECT_TRUE(u.type == kNalSps || u.type == kNalPps || u.type == kNalSei) << u.type;
      }
    }
    if (key) {  // SPS and PPS repeated with every IDR frame, so a receiver can join there
      EXPECT_NE(std::find(types.begin(), types.end(), kNalSps), types.end());
      EXPECT_NE(std::find(types.begin(), types.end(), kNalPps), types.end());
    }
  }
  EXPECT_EQ(idr, 10);  // one slice a frame: no sliced threads
  EXPECT_EQ(p, 290);

  // The SPS: baseline (profile_idc 66, constrained: constraint_set1), 640x360 after cropping.
  const Packet& first = run.packets[0];
  const NalUnit sps = ParseAnnexB(first.data.data(), first.data.size())[0];
  ASSERT_EQ(sps.type, kNalSps);
  const Sps s = ParseSps(first.data.data() + sps.offset, sps.size);
  EXPECT_EQ(s.profile_idc, 66u);
  EXPECT_TRUE(s.constraint_flags & 0x40) << "constraint_set1_flag: constrained baseline";
  EXPECT_EQ(s.width, 640);
  EXPECT_EQ(s.height, 360);

  // x264 writes its version and every setting in the first frame's SEI: it is really x264, with
  // the settings asked for.
  const std::string all(first.data.begin(), first.data.end());
  for (const char* want : {"x264 - core", "cabac=0", "bframes=0", "threads=1", "lookahead_threads=1",
                           "sliced_threads=0", "keyint=30", "scenecut=0", "rc_lookahead=0", "bitrate=4000",
                           "vbv_maxrate=4000", "vbv_bufsize=4000"}) {
    EXPECT_NE(all.find(want), std::string::npos) << want;
  }
  std::printf("%s\n", all.substr(all.find("x264 - core"), 40).c_str());
}

TEST(Stream, BitrateOverTenSecondsWithinTenPercentAt640x360) { ExpectTenSecondsWithinTarget(640, 360); }

// The band. Measured on this content (textured, panning 3 px a frame, sensor noise) at 4000
// kbit/s, x264 ultrafast: 36.2-42.6 dB (mean 37.4) against what the colour conversion alone leaves,
// the codec's own loss; 32.4-35.2 dB (mean 33.5) end to end, which also holds the 4:2:0 chroma loss
// on the content's hard colour edges (33.7 dB alone). The I frames are the best, the P frames late
// in a GOP the worst. The bounds leave about 2 dB for another libx264 build and catch a wrong
// bitrate, preset or colour matrix (each moves the figures by several dB).
TEST(Stream, PsnrStaysInItsBandAt640x360) {
  const TenSeconds& run = RunTenSeconds(640, 360);
  for (FrameStatus s : run.status) EXPECT_EQ(s, FrameStatus::kOk);
  const Band codec = BandOf(run.psnr_codec);
  const Band e2e = BandOf(run.psnr_end_to_end);
  std::printf("PSNR codec only: min %.2f mean %.2f max %.2f dB; end to end: min %.2f mean %.2f max %.2f dB\n",
              codec.min, codec.mean, codec.max, e2e.min, e2e.mean, e2e.max);
  EXPECT_GE(codec.min, 34.0);
  EXPECT_LE(codec.max, 45.0);
  EXPECT_GE(e2e.min, 30.0);
  EXPECT_LE(e2e.max, 37.5);
}

// ---------------------------------------------------------------------------------------------
// Lost packets.

class Drops : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    frames_ = new std::vector<RgbImage>(SyntheticVideo(640, 360).Frames(90));
    clean_ = new ThroughCodecResult(ThroughCodec(H264Options(), Views(*frames_)));
  }
  static void TearDownTestSuite() {
    delete clean_;
    delete frames_;
  }
  static ThroughCodecResult WithDrops(const std::vector<int>& lost) {
    std::vector<bool> drop(frames_->size(), false);
    for (int k : lost) drop[k] = true;
    return ThroughCodec(H264Options(), Views(*frames_), drop);
  }
  // Frames [from, to) are damaged: not kOk, and none equals the clean decode.
  static void ExpectDamaged(const ThroughCodecResult& r, int from, int to) {
    for (int k = from; k < to; ++k) {
      const DecodedFrame& f = r.frames[k];
      EXPECT_NE(f.status, FrameStatus::kOk) << "frame " << k;
      EXPECT_FALSE(f.error.empty()) << "frame " << k;
      if (f.status == FrameStatus::kDecodedWithErrors) {
        EXPECT_NE(f.image.data, clean_->frames[k].image.data) << "frame " << k;
      } else {
        EXPECT_TRUE(f.image.empty()) << "frame " << k;
      }
    }
  }
  // Frames [from, to) are as without drops, bit for bit.
  static void ExpectClean(const ThroughCodecResult& r, int from, int to) {
    for (int k = from; k < to; ++k) {
      EXPECT_EQ(r.frames[k].status, FrameStatus::kOk) << "frame " << k << ": " << r.frames[k].error;
      EXPECT_TRUE(r.frames[k].image.data == clean_->frames[k].image.data) << "frame " << k;
    }
  }
  static std::vector<RgbImage>* frames_;
  static ThroughCodecResult* clean_;
};
std::vector<RgbImage>* Drops::frames_ = nullptr;
ThroughCodecResult* Drops::clean_ = nullptr;

TEST_F(Drops, CleanRunDecodesEveryFrame) {
  for (const DecodedFrame& f : clean_->frames) {
    EXPECT_EQ(f.status, FrameStatus::kOk) << f.error;
    EXPECT_EQ(f.image.width, 640);
    EXPECT_EQ(f.image.height, 360);
  }
  // The packets the drops see are the clean run's: the encoder does not know about the link.
  const ThroughCodecResult r = WithDrops({40});
  for (std::size_t k = 0; k < r.packets.size(); ++k) EXPECT_EQ(r.packets[k].data, clean_->packets[k].data);
}

TEST_F(Drops, LostPFrameDamagesThePicturesUntilTheNextIdr) {
  const ThroughCodecResult r = WithDrops({40});
  ExpectClean(r, 0, 40);
  EXPECT_EQ(r.frames[40].status, FrameStatus::kNoPicture);
  EXPECT_NE(r.frames[40].error.find("lost"), std::string::npos);
  ExpectDamaged(r, 41, 60);
  for (int k = 41; k < 60; ++k) {
    EXPECT_EQ(r.frames[k].status, FrameStatus::kDecodedWithErrors) << "frame " << k;
    EXPECT_NE(r.frames[k].error.find("Decoding failed for a P frame"), std::string::npos) << r.frames[k].error;
    EXPECT_NE(r.frames[k].error.find("frame 40 was lost"), std::string::npos) << r.frames[k].error;
    EXPECT_LT(Psnr(r.frames[k].image, clean_->frames[k].image), 35.0) << "visibly damaged, frame " << k;
  }
  ExpectClean(r, 60, 90);
  EXPECT_EQ(r.bytes_sent + r.packets[40].data.size(), clean_->bytes_sent);
}

TEST_F(Drops, LostIdrFrameDamagesThePicturesUntilTheNextIdr) {
  const ThroughCodecResult r = WithDrops({30});
  ExpectClean(r, 0, 30);
  EXPECT_EQ(r.frames[30].status, FrameStatus::kNoPicture);
  EXPECT_TRUE(r.frames[30].keyframe);
  ExpectDamaged(r, 31, 60);
  int pictures = 0;
  for (int k = 31; k < 60; ++k) pictures += r.frames[k].status == FrameStatus::kDecodedWithErrors;
  std::printf("after the lost IDR frame 30, %d of frames 31-59 show a (damaged) picture\n", pictures);
  ExpectClean(r, 60, 90);
}

TEST_F(Drops, LostFirstIdrFrameLeavesNothingToDecodeUntilTheNextIdr) {
  const ThroughCodecResult r = WithDrops({0});
  for (int k = 0; k < 30; ++k) {
    EXPECT_EQ(r.frames[k].status, FrameStatus::kNoPicture) << "frame " << k;
    EXPECT_TRUE(r.frames[k].image.empty());
  }
  // No SPS or PPS yet: libavcodec has nothing to decode a P slice with.
  EXPECT_NE(r.frames[1].error.find("Decoding failed for a P frame (frame 1)"), std::string::npos) << r.frames[1].error;
  EXPECT_NE(r.frames[1].error.find("PPS"), std::string::npos) << r.frames[1].error;
  ExpectClean(r, 30, 90);
}

TEST_F(Drops, SeveralLossesInOneGopAndAcrossGops) {
  const ThroughCodecResult r = WithDrops({5, 6, 7, 20, 59, 60, 75});
  ExpectClean(r, 0, 5);
  ExpectDamaged(r, 5, 30);
  EXPECT_NE(r.frames[8].error.find("frames 5 to 7 were lost"), std::string::npos) << r.frames[8].error;
  EXPECT_NE(r.frames[25].error.find("frames 5 to 7 were lost"), std::string::npos) << "the first cause stays";
  ExpectClean(r, 30, 59);
  ExpectDamaged(r, 59, 90);  // 60 (IDR) lost too: damaged to the end
}

// ---------------------------------------------------------------------------------------------
// Damaged input: reported, never a crash.

TEST_F(Drops, TruncatedGarbageAndEmptyPacketsAreReported) {
  const std::vector<Packet>& packets = clean_->packets;
  H264Decoder decoder(640, 360);
  for (int k = 0; k < 5; ++k) ASSERT_EQ(decoder.Decode(packets[k]).status, FrameStatus::kOk);

  DecodedFrame empty = decoder.Decode(nullptr, 0, 5);
  EXPECT_EQ(empty.status, FrameStatus::kNoPicture);
  EXPECT_NE(empty.error.find("empty"), std::string::npos) << empty.error;

  std::mt19937_64 rng(7);
  std::vector<std::uint8_t> garbage(5000);
  for (auto& b : garbage) b = static_cast<std::uint8_t>(rng() | 1);  // no 00 00 01 in it
  DecodedFrame g = decoder.Decode(garbage.data(), garbage.size(), 6);
  EXPECT_EQ(g.status, FrameStatus::kNoPicture);
  EXPECT_NE(g.error.find("no H.264 start code"), std::string::npos) << g.error;

  // Random bytes behind a start code and a plausible slice header byte.
  std::vector<std::uint8_t> fake = {0, 0, 0, 1, 0x41};
  for (int i = 0; i < 3000; ++i) fake.push_back(static_cast<std::uint8_t>(rng()));
  DecodedFrame f = decoder.Decode(fake.data(), fake.size(), 7);
  EXPECT_NE(f.status, FrameStatus::kOk);
  EXPECT_FALSE(f.error.empty());

  // A real P packet cut to a third: whatever libavcodec makes of it, it is not clean.
  DecodedFrame t = decoder.Decode(packets[8].data.data(), packets[8].data.size() / 3, 8);
  EXPECT_NE(t.status, FrameStatus::kOk);
  for (int k = 9; k < 30; ++k) EXPECT_NE(decoder.Decode(packets[k]).status, FrameStatus::kOk) << "frame " << k;
  // The next IDR frame, cut in half: still damaged.
  DecodedFrame half = decoder.Decode(packets[30].data.data(), packets[30].data.size() / 2, 30);
  EXPECT_NE(half.status, FrameStatus::kOk);
  EXPECT_TRUE(half.keyframe);
  for (int k = 31; k < 60; ++k) EXPECT_NE(decoder.Decode(packets[k]).status, FrameStatus::kOk) << "frame " << k;
  // A whole IDR frame: clean again, bit for bit.
  for (int k = 60; k < 90; ++k) {
    const DecodedFrame d = decoder.Decode(packets[k]);
    EXPECT_EQ(d.status, FrameStatus::kOk) << d.error;
    EXPECT_TRUE(d.image.data == clean_->frames[k].image.data) << "frame " << k;
  }
}

TEST_F(Drops, PacketOfAnotherSizeIsRefused) {
  const SyntheticVideo small(320, 240);
  H264Encoder encoder(Size(320, 240));
  const Packet p = encoder.Encode(small.Frame(0).View());
  H264Decoder decoder(640, 360);
  const DecodedFrame d = decoder.Decode(p);
  EXPECT_EQ(d.status, FrameStatus::kNoPicture);
  EXPECT_NE(d.error.find("320x240"), std::string::npos) << d.error;
  EXPECT_TRUE(d.image.empty());
}

TEST_F(Drops, MutatedPacketsNeverCrashTheDecoder) {
  std::mt19937_64 rng(11);
  H264Decoder decoder(640, 360);
  int reported = 0;
  for (int k = 0; k < 90; ++k) {
    std::vector<std::uint8_t> bytes = clean_->packets[k].data;
    switch (rng() % 4) {
      case 0:  // flip bytes
        for (int i = 0; i < 8; ++i) bytes[rng() % bytes.size()] ^= static_cast<std::uint8_t>(1 + rng() % 255);
        break;
      case 1:  // cut
        bytes.resize(rng() % bytes.size());
        break;
      case 2:  // zero a run
        std::fill_n(bytes.begin() + static_cast<long>(rng() % bytes.size() / 2), bytes.size() / 4, 0);
        break;
      default:  // append garbage
        for (int i = 0; i < 200; ++i) bytes.push_back(static_cast<std::uint8_t>(rng()));
        break;
    }
    const DecodedFrame d = decoder.Decode(bytes.data(), bytes.size(), k);
    if (d.status != FrameStatus::kNoPicture) {
      EXPECT_EQ(d.image.width, 640);
      EXPECT_EQ(d.image.height, 360);
    } else {
      EXPECT_TRUE(d.image.empty());
    }
    reported += d.status != FrameStatus::kOk;
  }
  EXPECT_GT(reported, 45);
}

// ---------------------------------------------------------------------------------------------
// Determinism (lockstep simulation): the same frames and drops give the same bytes.

std::uint64_t DigestOf(const ThroughCodecResult& r) {
  std::uint64_t h = Fnv1a(nullptr, 0);
  for (const Packet& p : r.packets) h = Fnv1a(p.data.data(), p.data.size(), h);
  for (const DecodedFrame& f : r.frames) {
    const std::uint8_t status = static_cast<std::uint8_t>(f.status);
    h = Fnv1a(&status, 1, h);
    h = Fnv1a(f.image.data.data(), f.image.data.size(), h);
    h = Fnv1a(reinterpret_cast<const std::uint8_t*>(f.error.data()), f.error.size(), h);
  }
  return h;
}

TEST_F(Drops, SameInputAndDropsGiveIdenticalBytes) {
  const std::vector<int> lost = {7, 31, 64};
  const ThroughCodecResult a = WithDrops(lost);
  const ThroughCodecResult b = WithDrops(lost);
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (std::size_t k = 0; k < a.frames.size(); ++k) {
    EXPECT_EQ(a.packets[k].data, b.packets[k].data) << "packet " << k;
    EXPECT_EQ(a.frames[k].status, b.frames[k].status) << "frame " << k;
    EXPECT_TRUE(a.frames[k].image.data == b.frames[k].image.data) << "frame " << k;
    EXPECT_EQ(a.frames[k].error, b.frames[k].error) << "frame " << k;
  }
  EXPECT_EQ(DigestOf(a), DigestOf(b));
  EXPECT_NE(DigestOf(a), DigestOf(WithDrops({7, 31, 65}))) << "the drop pattern matters";
  EXPECT_NE(DigestOf(a), DigestOf(*clean_));
  std::printf("digest of 90 frames, drops at 7 31 64: %016llx\n", static_cast<unsigned long long>(DigestOf(a)));
}

TEST_F(Drops, AFreshProcessGivesTheSameBytes) {
  const std::vector<int> lost = {7, 31, 64};
  const std::uint64_t here = DigestOf(WithDrops(lost));
  int pipe_fd[2];
  ASSERT_EQ(pipe(pipe_fd), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {  // a new address space: other heap addresses, the codecs opened anew
    close(pipe_fd[0]);
    std::vector<std::uint8_t> noise(1 << 20, 1);  // shift the heap
    const std::uint64_t there = DigestOf(WithDrops(lost)) + noise[12345] - 1;
    const ssize_t written = write(pipe_fd[1], &there, sizeof there);
    _exit(written == static_cast<ssize_t>(sizeof there) ? 0 : 1);
  }
  close(pipe_fd[1]);
  std::uint64_t there = 0;
  const ssize_t got = read(pipe_fd[0], &there, sizeof there);
  close(pipe_fd[0]);
  int wstatus = 0;
  waitpid(child, &wstatus, 0);
  ASSERT_EQ(got, static_cast<ssize_t>(sizeof there));
  ASSERT_TRUE(WIFEXITED(wstatus) && WEXITSTATUS(wstatus) == 0);
  EXPECT_EQ(here, there);
}

TEST_F(Drops, StrideDoesNotChangeThePackets) {
  // The same frames with 64 bytes of padding per row encode to the same bytes.
  std::vector<std::vector<std::uint8_t>> padded;
  std::vector<RgbView> views;
  for (int k = 0; k < 10; ++k) {
    const RgbImage& f = (*frames_)[k];
    const std::size_t stride = 640 * 3 + 64;
    padded.emplace_back(stride * 360, 0xAB);
    for (int y = 0; y < 360; ++y) std::memcpy(padded.back().data() + y * stride, f.data.data() + y * 640 * 3, 640 * 3);
    views.push_back({padded.back().data(), 640, 360, stride});
  }
  H264Encoder encoder;
  for (int k = 0; k < 10; ++k) EXPECT_EQ(encoder.Encode(views[k]).data, clean_->packets[k].data) << k;
}

// ---------------------------------------------------------------------------------------------
// 1280x720, the drone's other live mode.

TEST(Hd720, BitrateOverTenSecondsWithinTenPercent) { ExpectTenSecondsWithinTarget(1280, 720); }

TEST(Hd720, DecodesAt1280x720WithIdrEvery30FramesAndItsPsnrBand) {
  const TenSeconds& run = RunTenSeconds(1280, 720);
  for (const Packet& p : run.packets) EXPECT_EQ(p.keyframe, p.frame_index % 30 == 0) << p.frame_index;
  const NalUnit sps = ParseAnnexB(run.packets[0].data.data(), run.packets[0].data.size())[0];
  const Sps s = ParseSps(run.packets[0].data.data() + sps.offset, sps.size);
  EXPECT_EQ(s.width, 1280);
  EXPECT_EQ(s.height, 720);
  for (FrameStatus st : run.status) EXPECT_EQ(st, FrameStatus::kOk);
  const Band codec = BandOf(run.psnr_codec);
  const Band e2e = BandOf(run.psnr_end_to_end);
  std::printf("1280x720 PSNR codec only: min %.2f mean %.2f max %.2f dB; end to end: min %.2f mean %.2f max %.2f dB\n",
              codec.min, codec.mean, codec.max, e2e.min, e2e.mean, e2e.max);
  // Four times the pixels at the same rate, but the same scene at twice the resolution, so
  // smoother per pixel: measured 36.9-40.7 dB codec only, 35.1-38.1 dB end to end. Bounds as at
  // 640x360.
  EXPECT_GE(codec.min, 34.0);
  EXPECT_LE(codec.max, 45.0);
  EXPECT_GE(e2e.min, 32.0);
  EXPECT_LE(e2e.max, 40.5);
}

// ---------------------------------------------------------------------------------------------
// Bad options and inputs, refused naming what is wrong.

void ExpectRefused(const H264Options& o, const std::string& field) {
  try {
    H264Encoder encoder(o);
    ADD_FAILURE() << "accepted; expected a complaint about " << field;
  } catch (const CodecError& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(Options, DefaultsAreTheDrones) {
  const H264Options o;
  EXPECT_EQ(o.width, 640);
  EXPECT_EQ(o.height, 360);
  EXPECT_EQ(o.fps, 30);
  EXPECT_EQ(o.bitrate_kbps, 4000);
  EXPECT_EQ(o.profile, "baseline");
  EXPECT_EQ(o.preset, "ultrafast");
  EXPECT_EQ(o.keyframe_interval, 30);
  EXPECT_EQ(o.threads, 1);
  EXPECT_NO_THROW(Validate(o));
}

TEST(Options, BadOptionsAreRefusedNamingTheField) {
  auto with = [](auto change) {
    H264Options o;
    change(o);
    return o;
  };
  ExpectRefused(with([](H264Options& o) { o.width = 641; }), "H264Options.width: 641 is odd");
  ExpectRefused(with([](H264Options& o) { o.width = 0; }), "H264Options.width: 0 is outside 16..4096");
  ExpectRefused(with([](H264Options& o) { o.height = 8192; }), "H264Options.height");
  ExpectRefused(with([](H264Options& o) { o.fps = 0; }), "H264Options.fps");
  ExpectRefused(with([](H264Options& o) { o.bitrate_kbps = -5; }), "H264Options.bitrate_kbps");
  ExpectRefused(with([](H264Options& o) { o.profile = "extended"; }),
                "H264Options.profile: \"extended\" is not one of baseline, main, high");
  ExpectRefused(with([](H264Options& o) { o.preset = "turbo"; }), "H264Options.preset");
  ExpectRefused(with([](H264Options& o) { o.keyframe_interval = 0; }), "H264Options.keyframe_interval");
  ExpectRefused(with([](H264Options& o) { o.threads = 2; }), "H264Options.threads: 2; must be 1");
  EXPECT_THROW(H264Decoder(639, 360), CodecError);
  EXPECT_THROW(ThroughCodec(with([](H264Options& o) { o.fps = -1; }), {}), CodecError);
}

TEST(Options, BadFramesAreRefusedNamingWhatIsWrong) {
  H264Encoder encoder;
  const RgbImage small(320, 240);
  const RgbImage right(640, 360);
  auto message = [&](const RgbView& v) {
    try {
      encoder.Encode(v);
    } catch (const CodecError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message(small.View()).find("frame: 320x240, the codec's size is 640x360"), std::string::npos)
      << message(small.View());
  EXPECT_NE(message({nullptr, 640, 360, 1920}).find("frame.data: null"), std::string::npos);
  EXPECT_NE(message({right.data.data(), 640, 360, 100}).find("frame.stride: 100 bytes"), std::string::npos);
  EXPECT_EQ(encoder.frames_encoded(), 0);
  EXPECT_NO_THROW(encoder.Encode(right.View()));
  try {
    ThroughCodec(H264Options(), {right.View(), right.View()}, {true});
    ADD_FAILURE() << "a mask of the wrong length was accepted";
  } catch (const CodecError& e) {
    EXPECT_NE(std::string(e.what()).find("drop has 1 entries for 2 frames"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------------------------------------
// Colour conversion: BT.601, limited range.

TEST(Colour, Bt601LimitedRangeLevels) {
  auto yuv = [](std::uint8_t r, std::uint8_t g, std::uint8_t b) {
    RgbImage img(16, 16);
    for (std::size_t i = 0; i < img.data.size(); i += 3) img.data[i] = r, img.data[i + 1] = g, img.data[i + 2] = b;
    std::vector<std::uint8_t> y(256), cb(64), cr(64);
    RgbToYuv420(img.View(), y.data(), 16, cb.data(), 8, cr.data(), 8);
    return std::vector<int>{y[0], cb[0], cr[0]};
  };
  EXPECT_EQ(yuv(0, 0, 0), (std::vector<int>{16, 128, 128}));
  EXPECT_EQ(yuv(255, 255, 255), (std::vector<int>{235, 128, 128}));
  EXPECT_EQ(yuv(128, 128, 128), (std::vector<int>{126, 128, 128}));
  EXPECT_EQ(yuv(255, 0, 0), (std::vector<int>{81, 90, 240}));  // BT.601 red
  EXPECT_EQ(yuv(0, 255, 0), (std::vector<int>{145, 54, 34}));
  EXPECT_EQ(yuv(0, 0, 255), (std::vector<int>{41, 240, 110}));
  // And back: every flat colour within 2 levels (8-bit rounding of the limited range).
  int worst = 0;
  RgbImage img(16, 16), back;
  std::vector<std::uint8_t> y(256), cb(64), cr(64);
  for (int r = 0; r < 256; r += 5) {
    for (int g = 0; g < 256; g += 5) {
      for (int b = 0; b < 256; b += 5) {
        for (std::size_t i = 0; i < img.data.size(); i += 3) {
          img.data[i] = static_cast<std::uint8_t>(r), img.data[i + 1] = static_cast<std::uint8_t>(g),
          img.data[i + 2] = static_cast<std::uint8_t>(b);
        }
        RgbToYuv420(img.View(), y.data(), 16, cb.data(), 8, cr.data(), 8);
        Yuv420ToRgb(y.data(), 16, cb.data(), 8, cr.data(), 8, 16, 16, &back);
        for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(back.data[c] - img.data[c]));
      }
    }
  }
  EXPECT_LE(worst, 2);
}

}  // namespace
}  // namespace imav::codec
