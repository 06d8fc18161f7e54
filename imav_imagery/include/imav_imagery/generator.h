// The test imagery: a seeded scene (the arena's façade with its door and window, textured, lit,
// with distractors and occluders), a camera pose, the camera's effects, and the ground truth of
// every frame (outer and inner corners by cv::projectPoints, what is visible). Every condition's
// range is in ConditionRanges (README.md gives them with their reasons).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "imav_imagery/camera_effects.h"
#include "imav_imagery/config.h"
#include "imav_imagery/rasteriser.h"

namespace imav::imagery {

enum class ViewKind {
  kFull,      // the door or the window (or both) wholly in view, unoccluded
  kPartial,   // a frame cut by the image border, or partly hidden by an occluder
  kNegative,  // no red or blue frame: frames painted other colours or not at all, red and blue distractors
};
std::string Name(ViewKind kind);
bool ParseViewKind(const std::string& name, ViewKind* kind);

// The ranges conditions are drawn from (uniformly unless said otherwise).
struct ConditionRanges {
  double distance_min_m = 1.5, distance_max_m = 16.0;  // camera to the aimed-at frame's centre
  double azimuth_max_deg = 30.0;    // line of sight to the frame vs the façade's normal, horizontally
  double elevation_max_deg = 20.0;  // ... and vertically (camera height kept within 0.3-3.5 m)
  double roll_max_deg = 30.0;
  // Paint (sRGB-like HSV of the reflectance): red hue -10..12 deg, blue 200..235 deg.
  double red_hue_min = -10, red_hue_max = 12, red_sat_min = 0.6, red_val_min = 0.35, red_val_max = 0.95;
  double blue_hue_min = 200, blue_hue_max = 235, blue_sat_min = 0.55, blue_val_min = 0.30, blue_val_max = 0.95;
  double wall_sat_max = 0.15, wall_val_min = 0.45, wall_val_max = 0.95;
  double brightness_min = 0.5, brightness_max = 1.4;  // auto-exposure error
  double wb_min = 0.85, wb_max = 1.18;                // red and blue white-balance gains
  double gamma_min = 1.8, gamma_max = 2.4;
  double optical_blur_max_px = 1.5;
  double motion_blur_max_px = 6.0;  // drawn in half the images
  double noise_max = 8.0;           // grey levels
  double vignetting_max = 0.45;
  double bayer_probability = 0.3;
  int jpeg_quality_min = 40, jpeg_quality_max = 95;
  double jpeg_probability = 0.45, h264_probability = 0.2;  // else uncompressed (h264 only with a codec)
};

// Forced values for a condition set (e.g. every image at JPEG quality 40).
struct Overrides {
  std::optional<int> jpeg_quality;
  bool h264 = false;            // every image through the H.264 round trip
  bool uncompressed = false;
  std::optional<double> distance_min_m, distance_max_m;
  bool clean = false;           // no blur, noise, vignetting, Bayer or compression; nominal exposure
};

struct FrameTruth {
  std::string id;                          // "door" or "window"
  std::array<Eigen::Vector2d, 4> outer;    // raw pixels, TL TR BR BL (cv::projectPoints); NaN behind the camera
  std::array<Eigen::Vector2d, 4> inner;    // the opening's corners, same order
  std::array<bool, 4> corner_visible{};    // in the image (3 px clear) with its neighbourhood unoccluded
  bool fully_visible = false;  // band and outline in the image (4 px clear of the border), nothing in front
  bool partly_visible = false;  // some of the band visible, not all of it
  bool occluded = false;        // something in front of part of the band (within the image)
  double height_px = 0;         // the shorter of the two vertical outer sides
  double bar_px = 0;            // the band's width in pixels, the mean over its sides' middles
  double distance_m = 0;        // camera to the frame's outer centre
  double view_angle_deg = 0;    // line of sight to the frame's centre vs the façade's normal
};

struct Conditions {
  ViewKind kind = ViewKind::kFull;
  uint64_t seed = 0;
  std::string target;  // the frame the camera was aimed at ("door", "window", "both", or a distractor)
  double facade_distance_m = 0, azimuth_deg = 0, elevation_deg = 0, roll_deg = 0;
  std::string wall_texture, ground_texture, background;
  std::array<double, 3> wall_hsv{}, red_hsv{}, blue_hsv{};
  bool outdoor = false, facade_shadow = false;
  double ambient = 0, sun = 0;
  double brightness = 1;
  CameraEffects effects;
  std::vector<std::string> distractors, occluders;
};

struct GeneratedImage {
  cv::Mat rgb;  // CV_8UC3, RGB
  std::vector<FrameTruth> frames;  // door, window
  Conditions conditions;
  CameraPose pose;
  double supersampled_fraction = 0;
};

class Generator {
 public:
  Generator(const ArenaSpec& arena, const CameraSpec& camera, const ConditionRanges& ranges = ConditionRanges());
  // `h264`, when given, is used for the images whose draw (or override) asks for H.264; without it
  // they are left uncompressed and the conditions say so.
  GeneratedImage Generate(ViewKind kind, uint64_t seed, const Overrides& overrides = Overrides(),
                          const H264RoundTrip* h264 = nullptr) const;
  const Rasteriser& rasteriser() const { return raster_; }
  const ArenaSpec& arena() const { return arena_; }
  const ConditionRanges& ranges() const { return ranges_; }

 private:
  ArenaSpec arena_;
  ConditionRanges ranges_;
  Rasteriser raster_;
};

// One JSON object (no newline) with the image's file name, conditions and truth.
std::string TruthJson(const GeneratedImage& image, const std::string& file);

}  // namespace imav::imagery
