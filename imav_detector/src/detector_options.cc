#include "imav_detector/detector_options.h"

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
  if (coarse_scale < 1 || coarse_scale > 4) bad << "coarse_scale must be 1-4 (got " << coarse_scale << "); ";
  finite_positive(min_opponent, "min_opponent");
  fraction(min_opponent_ratio, "min_opponent_ratio");
  fraction(min_other_margin_ratio, "min_other_margin_ratio");
  finite_positive(min_blob_area_px, "min_blob_area_px");
  fraction(max_band_fill, "max_band_fill");
  fraction(max_centre_fill, "max_centre_fill");
  finite_positive(canny_low, "canny_low");
  finite_positive(canny_high, "canny_high");
  if (canny_high < canny_low) bad << "canny_high must not be below canny_low; ";
  if (dilate_px < 0 || dilate_px > 5) bad << "dilate_px must be 0-5 (got " << dilate_px << "); ";
  fraction(poly_epsilon_ratio, "poly_epsilon_ratio");
  if (!(min_corner_angle_deg > 0.0 && min_corner_angle_deg < 90.0)) bad << "min_corner_angle_deg must lie in (0, 90); ";
  if (!(max_corner_angle_deg > 90.0 && max_corner_angle_deg < 180.0)) bad << "max_corner_angle_deg must lie in (90, 180); ";
  if (!(max_aspect >= 1.0) || !std::isfinite(max_aspect)) bad << "max_aspect must be >= 1; ";
  fraction(min_shape_iou, "min_shape_iou");
  finite_positive(min_edge_contrast, "min_edge_contrast");
  fraction(edge_contrast_ratio, "edge_contrast_ratio");
  if (max_samples_per_side < 8 || max_samples_per_side > 512) bad << "max_samples_per_side must be 8-512; ";
  finite_positive(max_line_residual_px, "max_line_residual_px");
  fraction(min_side_support, "min_side_support");
  if (!std::isfinite(border_margin_px) || border_margin_px < 0.0) bad << "border_margin_px must be >= 0; ";
  finite_positive(edge_point_sigma_px, "edge_point_sigma_px");
  finite_positive(min_corner_sigma_px, "min_corner_sigma_px");
  std::string s = bad.str();
  if (s.size() >= 2) s.resize(s.size() - 2);
  return s;
}

}  // namespace imav::detector
