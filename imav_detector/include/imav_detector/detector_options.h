// The detector's thresholds and sizes. Lengths and areas in pixels are stated for an image 640
// pixels wide and scale with the image (twice at 1280x720); the colour thresholds are fractions of
// a pixel's brightest channel, so one value holds from dim to bright light.
#pragma once

#include <string>

namespace imav::detector {

struct DetectorOptions {
  // Coarse search on the image binned by this factor; 0 picks width / 320 (2 at 640x360, 4 at
  // 1280x720), so the coarse image and its cost stay the same. Corners are refined at full resolution.
  int coarse_scale = 0;

  // Colour filter (the paper's opponent colours, eq. 1-2, normalised by brightness): a coarse pixel is
  // red when red is its brightest channel and its hue is within red_max_hue_deg of pure red, blue
  // when blue is brightest and its hue in [blue_min_hue_deg, blue_max_hue_deg]; its chroma
  // (max - min) / max then decides: at least min_chroma_seed for a blob's seeds, min_chroma_grow
  // for the pixels joined to them (a hysteresis: blurred thin bars are paler than their paint).
  double red_max_hue_deg = 25.0;
  double blue_min_hue_deg = 190.0, blue_max_hue_deg = 255.0;
  double min_chroma_seed = 0.40;
  double min_chroma_grow = 0.26;
  // ... or, averaged over 3 x 3 coarse pixels, at least min_chroma_local and local_chroma_margin
  // above the mean chroma of its surroundings (local_window_px wide): a pale, blurred thin bar
  // stands out from a neutral wall.
  double min_chroma_local = 0.14;
  double local_chroma_margin = 0.05;
  double local_window_px = 30.0;
  double min_value = 20.0;          // brightest channel (grey levels) below which colour is noise
  double min_span = 12.0;           // max - min (grey levels) below which the chroma is noise
  double min_blob_area_px = 80.0;   // coloured area of a candidate (at 640 wide)

  // Frame structure: a coloured band around an opening that is not of its colour.
  double max_band_fill = 0.75;      // colour area / outer quadrilateral area (a filled rectangle ~1)
  double max_centre_fill = 0.12;    // colour fraction of the quadrilateral's central half
  double poly_epsilon_ratio = 0.04;  // approxPolyDP tolerance, fraction of the outline's perimeter
  double min_corner_angle_deg = 45.0;  // interior angles of the quadrilateral
  double max_corner_angle_deg = 135.0;
  double max_aspect = 10.0;         // longest / shortest side

  // Subpixel refinement along the outer edges, on linear intensity (the tone curve undone).
  double gamma = 2.2;               // the camera's tone curve (sRGB-like)
  int max_samples_per_side = 48;
  double profile_radius_px = 8.0;   // each profile reaches this far either side of the expected edge (at 640 wide)
  double min_edge_contrast = 0.03;  // linear-intensity step that counts as an edge...
  double edge_contrast_ratio = 0.4;  // ... and at least this fraction of the frame's own contrast
  double max_line_residual_px = 1.0;  // edge points farther from their line are dropped (at 640 wide)
  double min_side_support = 0.5;    // inliers must span this fraction of each side
  double corner_support_px = 10.0;  // a corner is measured (valid) when both sides have edge points this near it (at 640 wide)
  double border_margin_px = 2.0;    // blobs this close to the border are cut by it (partial)

  // Corner uncertainty: sigma^2 = (line fit, points inflated for their correlation)^2 +
  // (corner_sigma_floor_px + corner_sigma_blur_ratio * the edges' blur)^2.
  double edge_point_sigma_px = 0.05;  // floor of the edge points' scatter about their line
  double corner_sigma_floor_px = 0.08;
  double corner_sigma_blur_ratio = 0.15;

  // Partial frames: cut by the image border, or partly hidden.
  bool report_partial = true;
  double min_partial_side_bars = 2.5;  // an outer side must be this many bar widths long

  // An empty string when the options are usable, else what is wrong.
  std::string Validate() const;
  // The coarse scale for an image `width` pixels wide.
  int CoarseScaleFor(int width) const;
};

// Every option with its name (the nodelet's private parameter and its key in config/detector.yaml):
// visit(const char* name, T* field) for T in int, double, bool.
template <class Visit>
void VisitOptions(DetectorOptions* o, Visit&& visit) {
  visit("coarse_scale", &o->coarse_scale);
  visit("red_max_hue_deg", &o->red_max_hue_deg);
  visit("blue_min_hue_deg", &o->blue_min_hue_deg);
  visit("blue_max_hue_deg", &o->blue_max_hue_deg);
  visit("min_chroma_seed", &o->min_chroma_seed);
  visit("min_chroma_grow", &o->min_chroma_grow);
  visit("min_chroma_local", &o->min_chroma_local);
  visit("local_chroma_margin", &o->local_chroma_margin);
  visit("local_window_px", &o->local_window_px);
  visit("min_value", &o->min_value);
  visit("min_span", &o->min_span);
  visit("min_blob_area_px", &o->min_blob_area_px);
  visit("max_band_fill", &o->max_band_fill);
  visit("max_centre_fill", &o->max_centre_fill);
  visit("poly_epsilon_ratio", &o->poly_epsilon_ratio);
  visit("min_corner_angle_deg", &o->min_corner_angle_deg);
  visit("max_corner_angle_deg", &o->max_corner_angle_deg);
  visit("max_aspect", &o->max_aspect);
  visit("gamma", &o->gamma);
  visit("max_samples_per_side", &o->max_samples_per_side);
  visit("profile_radius_px", &o->profile_radius_px);
  visit("min_edge_contrast", &o->min_edge_contrast);
  visit("edge_contrast_ratio", &o->edge_contrast_ratio);
  visit("max_line_residual_px", &o->max_line_residual_px);
  visit("min_side_support", &o->min_side_support);
  visit("corner_support_px", &o->corner_support_px);
  visit("border_margin_px", &o->border_margin_px);
  visit("edge_point_sigma_px", &o->edge_point_sigma_px);
  visit("corner_sigma_floor_px", &o->corner_sigma_floor_px);
  visit("corner_sigma_blur_ratio", &o->corner_sigma_blur_ratio);
  visit("report_partial", &o->report_partial);
  visit("min_partial_side_bars", &o->min_partial_side_bars);
}

}  // namespace imav::detector
