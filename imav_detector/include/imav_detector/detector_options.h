// The detector's thresholds and sizes, with defaults tuned on the simulator's images over its
// lighting range (ambient 0.25-0.9, sun on or off the façade, exposure 0.6-1.4, noise 0-6 grey levels).
#pragma once

#include <string>

namespace imav::detector {

struct DetectorOptions {
  // Coarse search on an image binned by this factor (1 = full resolution); corners are always
  // refined at full resolution.
  int coarse_scale = 2;

  // Colour filter (paper, eq. 1-2): a pixel is red when O1 = (R - G)/sqrt(2) and blue when
  // O2 = (B - G)/sqrt(2) passes both thresholds, in grey levels (0-255):
  double min_opponent = 10.0;    // absolute floor: keeps sensor noise in dark areas out
  // ... and relative to the pixel's brightest channel, so one threshold holds from dim to bright
  // light (the sky's faint blue, O2/max ~0.1, stays out; the frames' paint is above 0.6).
  double min_opponent_ratio = 0.35;
  // The red channel must exceed blue by this fraction of max (so magenta is not red) and vice versa.
  double min_other_margin_ratio = 0.15;
  double min_blob_area_px = 150.0;  // colour blobs smaller than this (full-resolution pixels) are noise

  // Frame structure: a coloured band around an opening that is not of the frame's colour.
  double max_band_fill = 0.75;     // colour area / outer quadrilateral area (a filled rectangle ~1)
  double max_centre_fill = 0.10;   // colour fraction of the quadrilateral's central half

  // Shape filter (paper): Canny on the opponent channel, dilation, contours fitted by a quadrilateral.
  double canny_low = 20.0;
  double canny_high = 50.0;
  int dilate_px = 1;                 // dilation radius (coarse pixels)
  double poly_epsilon_ratio = 0.04;  // approxPolyDP tolerance, fraction of the contour's perimeter
  double min_corner_angle_deg = 50.0;   // interior angles of the quadrilateral
  double max_corner_angle_deg = 130.0;
  double max_aspect = 6.0;          // longest / shortest side
  double min_shape_iou = 0.65;      // shape vs colour quadrilateral (the dilated edges lie ~1.5 px outside)

  // Subpixel refinement along the frame's outer edges.
  double min_edge_contrast = 12.0;  // opponent-channel step (grey levels) that counts as an edge...
  double edge_contrast_ratio = 0.5;  // ... and at least this fraction of the band's mean level
  int max_samples_per_side = 64;
  double max_line_residual_px = 0.8;  // edge points farther from the fitted line are dropped
  double min_side_support = 0.5;      // inliers must span this fraction of each side
  double border_margin_px = 2.0;      // frames touching the image border closer than this: partial
  double edge_point_sigma_px = 0.15;  // floor of the edge points' scatter about their line
  double min_corner_sigma_px = 0.1;   // floor of the reported corner uncertainty (model errors)

  // An empty string when the options are usable, else what is wrong.
  std::string Validate() const;
};

}  // namespace imav::detector
