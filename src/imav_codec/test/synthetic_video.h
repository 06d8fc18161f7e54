// Synthetic camera video for imav_codec's tests and benchmark (no dependency on imav_sim): a
// textured scene (multi-scale value noise under coloured rectangles and red and blue frames with
// hard edges) seen by a camera that pans about 3 px a frame, bobs and zooms a little, an object
// crossing it, and sensor noise (+-3 levels common to the channels, +-1 each). Seeded: the same bytes on every run. At any size the
// camera sees the same field of view (1280x720 sees the 640x360 scene at twice the resolution).
#pragma once

#include <cstdint>
#include <vector>

#include "imav_codec/h264.h"

namespace imav::codec::testing {

class SyntheticVideo {
 public:
  SyntheticVideo(int width, int height, std::uint64_t seed = 1);
  RgbImage Frame(int index) const;
  std::vector<RgbImage> Frames(int count) const;
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  int width_;
  int height_;
  std::uint64_t seed_;
  std::vector<std::uint8_t> texture_;  // kTextureSide^2 RGB, tiles seamlessly
};

std::vector<RgbView> Views(const std::vector<RgbImage>& images);

// PSNR over the three channels of two images of the same size, in dB (99 when identical).
double Psnr(const RgbImage& a, const RgbImage& b);

// FNV-1a, 64 bits.
std::uint64_t Fnv1a(const std::uint8_t* data, std::size_t size, std::uint64_t hash = 14695981039346656037ull);

}  // namespace imav::codec::testing
