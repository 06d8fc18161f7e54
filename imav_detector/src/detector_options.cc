#include "imav_detector/detector_options.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace imav::detector {

std::string DetectorOptions::Validate() const {
  std::ostringstream bad;
  auto finite_positive = [&](double v, const char* name) {
    if (!std::isfinite(v) || v <= 0.0) bad << name << " must be a positive number (got " << v << "); ";
  };
  auto fraction = [&](double v, const char* name) {
    if (!std::isfinite(v) || v <= 0.0 || v > 1.0) bad << name << " must lie in (0, 1] (got " << v << "); ";
  };
  auto non_negative = [&](double v, const char* name) {
    if (!std::isfinite(v) || v < 0.0) bad << name << " must be >= 0 (got " << v << "); ";
  };
  if (coarse_scale < 0 || coarse_scale > 8) bad << "coarse_scale must be 0 (automatic) or 1-8 (got " << coarse_scale << "); ";
  if (!(red_max_hue_deg > 0.0 && red_max_hue_deg < 60.0)) bad << "red_max_hue_deg must lie in (0, 60); ";
  if (!(blue_min_hue_deg > 180.0 && blue_min_hue_deg < 240.0)) bad << "blue_min_hue_deg must lie in (180, 240); ";
  if (!(blue_max_hue_deg > 240.0 && blue_max_hue_deg < 300.0)) bad << "blue_max_hue_deg must lie in (240, 300); ";
  fraction(min_chroma_seed, "min_chroma_seed");
  fraction(min_chroma_grow, "min_chroma_grow");
  if (min_chroma_grow > min_chroma_seed) bad << "min_chroma_grow must not exceed min_chroma_seed; ";
  fraction(min_chroma_local, "min_chroma_local");
  fraction(local_chroma_margin, "local_chroma_margin");
  if (!(local_window_px >= 3.0 && local_window_px <= 200.0)) bad << "local_window_px must lie in [3, 200]; ";
  non_negative(min_span, "min_span");
  non_negative(min_value, "min_value");
  finite_positive(min_blob_area_px, "min_blob_area_px");
  fraction(max_band_fill, "max_band_fill");
  fraction(max_centre_fill, "max_centre_fill");
  fraction(poly_epsilon_ratio, "poly_epsilon_ratio");
  if (!(min_corner_angle_deg > 0.0 && min_corner_angle_deg < 90.0)) bad << "min_corner_angle_deg must lie in (0, 90); ";
  if (!(max_corner_angle_deg > 90.0 && max_corner_angle_deg < 180.0)) bad << "max_corner_angle_deg must lie in (90, 180); ";
  if (!(max_aspect >= 1.0) || !std::isfinite(max_aspect)) bad << "max_aspect must be >= 1; ";
  if (!(gamma >= 1.0 && gamma <= 3.0)) bad << "gamma must lie in [1, 3]; ";
  if (max_samples_per_side < 8 || max_samples_per_side > 512) bad << "max_samples_per_side must be 8-512; ";
  if (!(profile_radius_px >= 3.0 && profile_radius_px <= 32.0)) bad << "profile_radius_px must lie in [3, 32]; ";
  finite_positive(min_edge_contrast, "min_edge_contrast");
  fraction(edge_contrast_ratio, "edge_contrast_ratio");
  finite_positive(max_line_residual_px, "max_line_residual_px");
  fraction(min_side_support, "min_side_support");
  finite_positive(corner_support_px, "corner_support_px");
  non_negative(border_margin_px, "border_margin_px");
  finite_positive(edge_point_sigma_px, "edge_point_sigma_px");
  finite_positive(corner_sigma_floor_px, "corner_sigma_floor_px");
  non_negative(corner_sigma_blur_ratio, "corner_sigma_blur_ratio");
  finite_positive(min_partial_side_bars, "min_partial_side_bars");
  std::string s = bad.str();
  if (s.size() >= 2) s.resize(s.size() - 2);
  return s;
}

int DetectorOptions::CoarseScaleFor(int width) const {
  if (coarse_scale > 0) return coarse_scale;
  return std::clamp(static_cast<int>(std::lround(width / 320.0)), 1, 8);
}

}  // namespace imav::detector
